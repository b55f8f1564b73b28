# sources of the ocp stage: added as they are written

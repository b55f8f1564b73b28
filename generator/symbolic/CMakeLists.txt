# sources of the symbolic stage: added as they are written

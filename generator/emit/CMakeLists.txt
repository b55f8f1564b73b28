# sources of the emit stage: added as they are written

# sources of the dsl stage: added as they are written

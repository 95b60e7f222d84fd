# DDS types: generated at build time by fastddsgen into the clickgo_idl target (see idl/README).

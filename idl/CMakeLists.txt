# curbside::idl — types generated from curbside.idl by fastddsgen at build time.

# Google Benchmark programs; `./curbside bench` runs them.

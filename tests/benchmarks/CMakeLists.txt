# Benchmark programs: each prints a table that reproduces the numbers in the README.

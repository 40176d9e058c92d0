# Part of an include cycle (tests/graphs/broken/include_cycle.yaml): a -> b -> a.
include: [cycle_a.yaml]

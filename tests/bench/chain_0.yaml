# Baseline for the dispatch-overhead benchmark: a source straight into a sink.
graph: chain_0
description: counter -> record (the chain benchmark's baseline)
max_in_flight: 4
nodes:
  src: {type: counter, params: {count: -1}}
  sink: {type: record}
edges:
  - src.value -> sink.in

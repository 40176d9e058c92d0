# Dispatch overhead: ten trivial nodes between a source and a sink. Compared with chain_0.yaml,
# (time(chain_10) - time(chain_0)) / (10 * frames) is the framework's cost per node per frame.
graph: chain_10
description: counter -> 10 x passthrough -> record
max_in_flight: 4
nodes:
  src: {type: counter, params: {count: -1}}
  p0: {type: passthrough}
  p1: {type: passthrough}
  p2: {type: passthrough}
  p3: {type: passthrough}
  p4: {type: passthrough}
  p5: {type: passthrough}
  p6: {type: passthrough}
  p7: {type: passthrough}
  p8: {type: passthrough}
  p9: {type: passthrough}
  sink: {type: record}
edges:
  - src.value -> p0.in
  - p0.out -> p1.in
  - p1.out -> p2.in
  - p2.out -> p3.in
  - p3.out -> p4.in
  - p4.out -> p5.in
  - p5.out -> p6.in
  - p6.out -> p7.in
  - p7.out -> p8.in
  - p8.out -> p9.in
  - p9.out -> sink.in

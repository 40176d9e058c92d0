# expect: GRAPHS/fragments/cycle_b.yaml:2:11: error: include cycle: GRAPHS/fragments/cycle_a.yaml -> GRAPHS/fragments/cycle_b.yaml -> GRAPHS/fragments/cycle_a.yaml
include: ../fragments/cycle_a.yaml
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in

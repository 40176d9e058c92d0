# expect: FILE:2:11: error: include '../fragments/no_such_cell.yaml' not found (looked for GRAPHS/fragments/no_such_cell.yaml)
include: [../fragments/no_such_cell.yaml]
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in

# expect: FILE:7:1: error: a graph file holds one YAML document; this is a second one
nodes:
  src: {type: counter}
  sink: {type: record}
edges:
  - src.value -> sink.in
---
nodes:
  other: {type: counter}

# Every node and edge option: sync policies, queue sizes and policies, a back edge, on_error.
graph: options
max_in_flight: 2
nodes:
  a: {type: counter, params: {count: 5}}
  b: {type: counter, params: {count: 5, start_ns: 1000}}
  add: {type: sum, sync: {policy: nearest, tolerance_ms: 2.5, primary: b}, on_error: skip}
  acc: {type: accumulate, sync: latest}
  sink: {type: record, on_error: stop}
edges:
  - a.value -> add.a
  - {from: b.value, to: add.b, queue: 2, policy: latest}
  - add.out -> acc.in
  - acc.out -> sink.in
  - {from: acc.out, to: acc.previous, back_edge: true}

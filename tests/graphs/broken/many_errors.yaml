# expect: FILE:10:40: error: node 'src': parameter 'count' = -5 is out of range >= -1
# expect: FILE:10:53: error: node 'src': parameter 'step_ns' = 0 is out of range >= 1
# expect: FILE:11:17: error: node 'scale': unknown node type 'afine' (did you mean 'affine'?)
# expect: FILE:12:45: error: node 'check': parameter 'fail_on' element 1: expects int, got '2.5'
# expect: FILE:12:62: error: node 'check': on_error must be 'stop' or 'skip', got 'skipp' (did you mean 'skip'?)
# expect: FILE:13:44: error: node 'sink': unknown parameter 'sleep_msec' for type 'record' (did you mean 'sleep_ms'?)
# expect: FILE:17:23: error: edge 'check.out -> sink.inn': node 'sink' (type 'record') has no input 'inn' (did you mean 'in'? inputs: in)
graph: several_mistakes
nodes:
  src: {type: counter, params: {count: -5, step_ns: 0}}
  scale: {type: afine}
  check: {type: fail, params: {fail_on: [1, 2.5]}, on_error: skipp}
  sink: {type: record, params: {metric: 7, sleep_msec: 1}}
edges:
  - src.value -> scale.in
  - scale.out -> check.in
  - check.out -> sink.inn

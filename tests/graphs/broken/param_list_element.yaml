# expect: FILE:4:45: error: node 'check': parameter 'fail_on' element 1: expects int, got 'two'
nodes:
  src: {type: counter}
  check: {type: fail, params: {fail_on: [1, two, 3]}}
  sink: {type: record}
edges:
  - src.value -> check.in
  - check.out -> sink.in

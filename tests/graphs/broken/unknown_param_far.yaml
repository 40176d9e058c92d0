# expect: FILE:3:33: error: node 'src': unknown parameter 'frequency_hz' for type 'counter' (parameters: count, step_ns, start_ns, period_ms, skip_every)
nodes:
  src: {type: counter, params: {frequency_hz: 30}}
  sink: {type: record}
edges:
  - src.value -> sink.in

# The hello plugin's nodes in one line: ramp -> scale -> record.
# Run it (from this folder, with the plugin built in ./build):
#   graspflow --plugin-path build run hello.yaml --stats
# The ramp emits 1.0, 1.5, 2.0, 2.5, 3.0; scaled by 2 and shifted by 1 that is 3, 4, 5, 6, 7,
# so the report's metric hello_value has count 5, sum 25, mean 5, min 3, max 7.
graph: hello
description: A ramp, scaled and shifted, recorded as a metric (the out-of-tree plugin example)
nodes:
  ramp:   {type: hello_ramp, params: {count: 5, start: 1.0, step: 0.5}}
  scale:  {type: hello_scale_offset, params: {gain: 2.0, offset: 1.0}}
  record: {type: hello_record, params: {metric: hello_value}}
edges:
  - ramp.value -> scale.in
  - scale.out -> record.in

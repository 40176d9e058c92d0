# expect: FILE:2:1: error: a graph file must be a YAML map with 'nodes' and 'edges', not a list
- src: {type: counter}
- sink: {type: record}

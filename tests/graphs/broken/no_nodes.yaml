# expect: FILE:3:8: error: graph 'nothing_here' has no nodes
graph: nothing_here
nodes: {}
edges: []

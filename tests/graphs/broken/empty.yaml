# expect: FILE: error: the graph file is empty: expected a map with 'nodes' and 'edges'

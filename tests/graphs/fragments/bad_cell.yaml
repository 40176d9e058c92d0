# A fragment with a mistake (tests/graphs/broken/include_fragment_error.yaml): the error must name this file.
nodes:
  camera: {type: countr}

// A shared library without a graspflow descriptor.
extern "C" int not_a_plugin_answer() { return 42; }

// io: files, videos and cameras in (image_files, depth_files, video_source, pcd_source), and
// what a graph found out (image_writer, json_writer, pcd_writer).
#include "io_nodes.hpp"

GRASPFLOW_PLUGIN("io", "0.1.0", graspflow::io::image_files_type(), graspflow::io::depth_files_type(),
                 graspflow::io::video_source_type(), graspflow::io::pcd_source_type(),
                 graspflow::io::image_writer_type(), graspflow::io::json_writer_type(),
                 graspflow::io::pcd_writer_type())

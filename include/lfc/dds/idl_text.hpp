#pragma once
// The IDL text of every message type this project builds, compiled in (generated from idl/ at
// configure time), so tools can embed schemas in recordings without finding idl/ at run time.
// Not real-time safe only in the sense that the first call builds a static table.

#include <string>
#include <vector>

namespace lfc::dds {

struct IdlFile {
  std::string path;  // relative to idl/, e.g. "geometry_msgs/msg/PoseStamped.idl"
  std::string text;  // the file as written
};

/// Every IDL file, in dependency order (a file's includes come before it).
const std::vector<IdlFile>& idl_files();

}  // namespace lfc::dds

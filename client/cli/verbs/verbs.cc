// The table of verbs: a new command is its file in this folder and a line here.
#include "cli/verbs/verbs.h"

namespace shuttle::cli {

std::vector<std::unique_ptr<Verb>> AllVerbs() {
  std::vector<std::unique_ptr<Verb>> verbs;
  verbs.push_back(MakePlanVerb());
  verbs.push_back(MakeExecuteVerb());
  verbs.push_back(MakeSweepVerb());
  verbs.push_back(MakeDescribeVerb());
  verbs.push_back(MakeStopVerb());
  verbs.push_back(MakeFleetRunVerb());
  verbs.push_back(MakeRunsVerb());
  verbs.push_back(MakeCalibrateVerb());
  verbs.push_back(MakeCalibrationsVerb());
  verbs.push_back(MakeIdentifyVerb());
  return verbs;
}

}  // namespace shuttle::cli

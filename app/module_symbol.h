// Modules of the program's own (the PNG renderer, the commands), loaded when they are needed so
// that a run which needs neither does not load their libraries.
#pragma once

#include <string>

namespace app {

// `symbol` of the module named like `build_path`, beside the running program (build/bin holds
// both), else at `build_path`, where the build put it. The module stays loaded for the rest of
// the run. NULL, with the loader's reasons in `why`, when neither place has it. `found_in`, where
// given, receives the module's path.
void* ModuleSymbol(const std::string& build_path, const char* symbol, std::string& why,
                   std::string* found_in = nullptr);

}  // namespace app

#include "module_symbol.h"

#include <dlfcn.h>

#include <filesystem>
#include <vector>

namespace app {

void* ModuleSymbol(const std::string& build_path, const char* symbol, std::string& why, std::string* found_in) {
  std::vector<std::string> places;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) places.push_back((self.parent_path() / std::filesystem::path(build_path).filename()).string());
  places.push_back(build_path);
  for (const std::string& place : places) {
    if (void* module = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (void* found = dlsym(module, symbol)) {
        if (found_in) *found_in = place;
        return found;
      }
    }
    why += (why.empty() ? "" : "; ") + std::string(dlerror());
  }
  return nullptr;
}

}  // namespace app

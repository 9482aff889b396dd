// The fuzz target of the loader links this instead of core's image_io.cpp: parseProject needs nothing of image
// I/O, and saveProject's tempPathFor is the only symbol that would pull image_io.o and with it OpenImageIO and
// its ~250 shared libraries, whose loading made each afl-fuzz execution take 0.3 s. Same contract as
// tempPathFor in core/image_io.h (not exercised by the fuzzer: it never saves).
#include "core/image_io.h"

#include <unistd.h>

#include <string>

namespace simplicia {

std::filesystem::path tempPathFor(const std::filesystem::path& target)
{
    std::string name = "."; // built with += : GCC 12 at -O3 warns falsely (-Wrestrict) on "." + std::string
    name += target.stem().string();
    name += ".simplicia-tmp-";
    name += std::to_string(::getpid());
    name += target.extension().string();
    return target.parent_path() / name;
}

} // namespace simplicia

#pragma once

#include <string>
#include <vector>

#include "Handle.hpp"

namespace bauvox::render::gl {

/// One shader stage's source, with the name used in compile errors.
struct StageSource {
    GLenum stage;
    std::string name;
    std::string source;
};

/// Compiles and links @p stages into a program. @throws Error with the compiler or linker log,
/// prefixed by the stage's file name.
Program buildProgram(const std::vector<StageSource>& stages);

/// Throws Error("<where>: GL error 0x...") if glGetError() reports anything.
void checkGlError(const char* where);

}  // namespace bauvox::render::gl

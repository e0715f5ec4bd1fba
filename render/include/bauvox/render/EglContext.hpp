#pragma once

#include <memory>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox::render {

/// No OpenGL 4.5 core context could be created (no EGL, no suitable driver).
class GlUnavailable : public Error {
public:
    using Error::Error;
};

/// An OpenGL 4.5 core context made through EGL with no window system: on a GPU through the EGL
/// device platform (NVIDIA), otherwise through Mesa's surfaceless platform (llvmpipe in software).
/// The context is current on the creating thread after construction. Move-only.
///
/// The environment variable BAUVOX_EGL_PLATFORM=device|surfaceless|default forces one platform.
class EglContext {
public:
    /// @throws GlUnavailable with every attempt's reason when no context can be made.
    EglContext();
    ~EglContext();
    EglContext(EglContext&&) noexcept;
    EglContext& operator=(EglContext&&) noexcept;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    /// Makes the context current on the calling thread. @throws GlUnavailable on failure.
    void makeCurrent();
    /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
    std::string description() const;
    /// Which EGL platform was used ("device", "surfaceless" or "default").
    const std::string& platform() const noexcept;

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace bauvox::render

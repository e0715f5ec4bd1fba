#pragma once

#include <utility>

#include "../GlFunctions.hpp"

namespace bauvox::render::gl {

/// A move-only owner of one OpenGL object name. @p Deleter has `static void destroy(GLuint)`.
/// Copying is deleted because two owners would delete the name twice; moving leaves the source empty.
template <class Deleter> class Handle {
public:
    Handle() noexcept = default;
    /// Takes ownership of @p id (0 means "no object").
    static Handle wrap(GLuint id) noexcept { return Handle(id); }

    ~Handle() { reset(); }
    Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;

    GLuint id() const noexcept { return id_; }
    explicit operator bool() const noexcept { return id_ != 0; }
    /// Gives up ownership without deleting; returns the name.
    GLuint release() noexcept { return std::exchange(id_, 0); }
    /// Deletes the object (if any) now.
    void reset() noexcept {
        if (id_ != 0) Deleter::destroy(std::exchange(id_, 0));
    }

private:
    explicit Handle(GLuint id) noexcept : id_(id) {}
    GLuint id_ = 0;
};

struct BufferDeleter { static void destroy(GLuint id) noexcept { glDeleteBuffers(1, &id); } };
struct TextureDeleter { static void destroy(GLuint id) noexcept { glDeleteTextures(1, &id); } };
struct FramebufferDeleter { static void destroy(GLuint id) noexcept { glDeleteFramebuffers(1, &id); } };
struct VertexArrayDeleter { static void destroy(GLuint id) noexcept { glDeleteVertexArrays(1, &id); } };
struct ShaderDeleter { static void destroy(GLuint id) noexcept { glDeleteShader(id); } };
struct ProgramDeleter { static void destroy(GLuint id) noexcept { glDeleteProgram(id); } };
struct QueryDeleter { static void destroy(GLuint id) noexcept { glDeleteQueries(1, &id); } };

using Buffer = Handle<BufferDeleter>;
using Texture = Handle<TextureDeleter>;
using Framebuffer = Handle<FramebufferDeleter>;
using VertexArray = Handle<VertexArrayDeleter>;
using Shader = Handle<ShaderDeleter>;
using Program = Handle<ProgramDeleter>;
using Query = Handle<QueryDeleter>;

/// glCreateBuffers etc. (GL 4.5 direct state access), wrapped.
inline Buffer createBuffer() {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    return Buffer::wrap(id);
}
inline Texture createTexture(GLenum target) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    return Texture::wrap(id);
}
inline Framebuffer createFramebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    return Framebuffer::wrap(id);
}
inline Query createQuery(GLenum target) {
    GLuint id = 0;
    glCreateQueries(target, 1, &id);
    return Query::wrap(id);
}
inline VertexArray createVertexArray() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    return VertexArray::wrap(id);
}

}  // namespace bauvox::render::gl

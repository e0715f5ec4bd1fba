#include "ProgramBuilder.hpp"

#include <cstdio>

#include "bauvox/core/Error.hpp"

namespace bauvox::render::gl {

namespace {
std::string infoLog(GLuint id, bool program) {
    GLint length = 0;
    program ? glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(id, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    program ? glGetProgramInfoLog(id, length, nullptr, log.data()) : glGetShaderInfoLog(id, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}
}  // namespace

Program buildProgram(const std::vector<StageSource>& stages) {
    std::vector<Shader> shaders;
    Program program = Program::wrap(glCreateProgram());
    for (const StageSource& s : stages) {
        Shader shader = Shader::wrap(glCreateShader(s.stage));
        const char* text = s.source.c_str();
        glShaderSource(shader.id(), 1, &text, nullptr);
        glCompileShader(shader.id());
        GLint ok = GL_FALSE;
        glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
        if (ok != GL_TRUE) throw Error("shader " + s.name + " does not compile:\n" + infoLog(shader.id(), false));
        glAttachShader(program.id(), shader.id());
        shaders.push_back(std::move(shader));
    }
    glLinkProgram(program.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string names;
        for (const StageSource& s : stages) names += (names.empty() ? "" : " + ") + s.name;
        throw Error("program " + names + " does not link:\n" + infoLog(program.id(), true));
    }
    for (const Shader& shader : shaders) glDetachShader(program.id(), shader.id());
    return program;
}

void checkGlError(const char* where) {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", error);
        throw Error(std::string(where) + ": OpenGL error " + code);
    }
}

}  // namespace bauvox::render::gl

#include "PassPrograms.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "ShaderInterface.hpp"
#include "ShaderLibrary.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

gl::Program buildFromLibrary(const std::string& vertex, const std::string& fragment,
                             const std::map<std::string, std::string>& insertions = {}) {
    const std::string defines = shader::shaderDefines();
    return gl::buildProgram({{GL_VERTEX_SHADER, vertex, ShaderLibrary::load(vertex, defines)},
                             {GL_FRAGMENT_SHADER, fragment, ShaderLibrary::load(fragment, defines, insertions)}});
}

/// Light ambient, light diffuse, headlight (0 or 1): u_lightTerms of both programs.
glm::vec3 lightTerms(const MeshLighting& lighting) {
    return {lighting.ambient, lighting.diffuse, lighting.headlight ? 1.0f : 0.0f};
}

}  // namespace

MeshPassProgram::MeshPassProgram() : program_(buildFromLibrary("mesh.vert", "mesh.frag")) {}

void MeshPassProgram::setView(const glm::mat4& viewProjection, const glm::vec3& eye) const {
    glProgramUniformMatrix4fv(id(), shader::kMeshViewProjection, 1, GL_FALSE, glm::value_ptr(viewProjection));
    glProgramUniform3fv(id(), shader::kMeshEye, 1, glm::value_ptr(eye));
}

void MeshPassProgram::setLighting(const MeshLighting& lighting) const {
    glProgramUniform3fv(id(), shader::kMeshTowardsLight, 1, glm::value_ptr(lighting.towardsLight));
    glProgramUniform3fv(id(), shader::kMeshLightTerms, 1, glm::value_ptr(lightTerms(lighting)));
}

void MeshPassProgram::setMaterial(const MeshMaterial& material) const {
    glProgramUniform4fv(id(), shader::kMeshMaterialTerms, 1, glm::value_ptr(material.terms));
    glProgramUniform4f(id(), shader::kMeshOverrideColour, material.colour.r, material.colour.g, material.colour.b,
                       material.overrideColour ? 1.0f : 0.0f);
}

void MeshPassProgram::setPeeling(int peelLayer, float opacityCap) const {
    glProgramUniform1i(id(), shader::kMeshPeelLayer, peelLayer);
    glProgramUniform1f(id(), shader::kMeshOpacityCap, opacityCap);
}

RaycastPassProgram::RaycastPassProgram(const std::string& layerCode)
    : program_(buildFromLibrary("fullscreen.vert", "raycast.frag", {{"layers", layerCode}})) {}

void RaycastPassProgram::setRays(const PixelRays& rays, int width, int height, const glm::mat4& viewProjection) const {
    glProgramUniform3fv(id(), shader::kRaycastEye, 1, glm::value_ptr(rays.eye));
    glProgramUniform3fv(id(), shader::kRaycastRight, 1, glm::value_ptr(rays.right));
    glProgramUniform3fv(id(), shader::kRaycastUp, 1, glm::value_ptr(rays.up));
    glProgramUniform3fv(id(), shader::kRaycastForward, 1, glm::value_ptr(rays.forward));
    glProgramUniform2f(id(), shader::kRaycastViewport, static_cast<float>(width), static_cast<float>(height));
    glProgramUniform2f(id(), shader::kRaycastProjection, rays.tanHalfFovY, rays.aspect);
    glProgramUniformMatrix4fv(id(), shader::kRaycastViewProjection, 1, GL_FALSE, glm::value_ptr(viewProjection));
}

void RaycastPassProgram::setStep(float step) const { glProgramUniform1f(id(), shader::kRaycastStep, step); }

void RaycastPassProgram::setDetailLevel(float level) const { glProgramUniform1f(id(), shader::kRaycastDetailLevel, level); }

void RaycastPassProgram::setTranslucentLayers(int count) const {
    glProgramUniform1i(id(), shader::kRaycastTranslucentLayers, count);
}

void RaycastPassProgram::setLighting(const MeshLighting& lighting) const {
    glProgramUniform3fv(id(), shader::kRaycastTowardsLight, 1, glm::value_ptr(lighting.towardsLight));
    glProgramUniform3fv(id(), shader::kRaycastLightTerms, 1, glm::value_ptr(lightTerms(lighting)));
}

const RaycastPassProgram& RaycastProgramCache::get(const std::string& layerCode) {
    auto it = programs_.find(layerCode);
    if (it == programs_.end()) {
        // Configurations come and go as the user switches modes; keep the cache small.
        if (programs_.size() >= 32) programs_.clear();
        it = programs_.emplace(layerCode, RaycastPassProgram(layerCode)).first;
    }
    return it->second;
}

}  // namespace bauvox::render

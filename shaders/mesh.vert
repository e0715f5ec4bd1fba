#version 450 core
// Pass 1: the building mesh. Positions and normals are in building coordinates.

layout(location = ATTRIB_POSITION) in vec3 a_position;
layout(location = ATTRIB_NORMAL) in vec3 a_normal;
layout(location = ATTRIB_COLOUR) in vec4 a_colour;
layout(location = ATTRIB_PART) in uint a_part;  // per instance: the part's index in Mesh::parts

layout(location = LOC_MESH_VIEW_PROJECTION) uniform mat4 u_viewProjection;

out vec3 v_position;
out vec3 v_normal;
out vec4 v_colour;
flat out uint v_part;

void main() {
    v_position = a_position;
    v_normal = a_normal;
    v_colour = a_colour;
    v_part = a_part;
    gl_Position = u_viewProjection * vec4(a_position, 1.0);
}

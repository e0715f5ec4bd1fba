#pragma once

// OpenGL 4.5 core entry points. They are linked directly from GLVND's libOpenGL, which dispatches
// to whichever context is current (EGL here, GLX/EGL inside Qt's widget), so no loader is needed.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#version 330 core
// The tip camera: world positions go to the fragment stage for its headlight.
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 color;
uniform mat4 mvp;
out vec4 v_color;
out vec3 v_world;
void main() {
  v_color = color;
  v_world = position;
  gl_Position = mvp * vec4(position, 1.0);
}

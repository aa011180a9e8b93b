#version 330 core
// A headlight at the lens, as on an inspection camera: a facet is lit by how squarely it faces the
// camera (its normal from the screen-space derivatives of the world position) and dims with
// distance. Lines (the path) are drawn unlit.
in vec4 v_color;
in vec3 v_world;
uniform vec3 eye;
uniform bool lit;
out vec4 frag_color;
void main() {
  if (!lit) {
    frag_color = v_color;
    return;
  }
  vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
  vec3 to_eye = eye - v_world;
  float d = length(to_eye);
  float facing = abs(dot(n, to_eye / max(d, 1e-6)));
  float falloff = 1.0 / (1.0 + 1.5 * d * d);
  // A faint 5 cm checker fixed to the solids: the wall is seen to move past as the arm is fed.
  vec3 cell = floor(v_world * 20.0);
  float checker = mod(cell.x + cell.y + cell.z, 2.0);
  frag_color = vec4(v_color.rgb * (0.18 + 0.82 * facing * falloff) * (0.9 + 0.1 * checker), 1.0);
}

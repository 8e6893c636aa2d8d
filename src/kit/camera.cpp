// Rays and a pinhole camera.
#include "kit/camera.hpp"

namespace kit {

mat3 Camera::world_from_camera() const {
    vec3 f = normalize(target - eye);
    vec3 s = normalize(cross(f, up));
    vec3 u = cross(s, f);
    return mat3(s, u, -f);
}

Ray Camera::ray(float x, float y) const {
    // Image plane at distance z in pixels, so that it spans fov_y over `height` pixels.
    float z = 0.5f * float(height) / std::tan(radians(fov_y_deg) * 0.5f);
    vec3 d_camera(x - 0.5f * float(width), 0.5f * float(height) - y, -z);
    return {eye, normalize(world_from_camera() * d_camera)};
}

Camera camera_classic_convention(vec3 eye, vec3 target, vec3 up, float shader_fov_deg, int width,
                                 int height) {
    float real_fov = 2.0f * std::atan(0.5f * std::tan(radians(shader_fov_deg) * 0.5f));
    return Camera{eye, target, up, glm::degrees(real_fov), width, height};
}

Camera fill_camera(Camera c, ivec2 size) {
    const float a0 = float(c.width) / float(c.height), a = float(size.x) / float(size.y);
    if (a < a0)
        c.fov_y_deg =
            glm::degrees(2.0f * std::atan(std::tan(radians(c.fov_y_deg) * 0.5f) * a0 / a));
    c.width = size.x, c.height = size.y;
    return c;
}

}  // namespace kit

// Rays and a pinhole camera: look-at, vertical field of view, pixel to ray.
// Pixel (x, y) has its centre at (x + 0.5, y + 0.5), row 0 at the top of the image.
#pragma once

#include "kit/math.hpp"

namespace kit {

struct Ray {
    vec3 origin{0.0f};
    vec3 dir{0.0f, 0.0f, -1.0f};  ///< unit length
    vec3 at(float t) const { return origin + t * dir; }
};

struct Camera {
    vec3 eye{0.0f, 0.0f, 5.0f};
    vec3 target{0.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y_deg = 45.0f;  ///< full vertical field of view
    int width = 640, height = 360;

    /// The world-space ray through image point (x, y), in pixels from the top-left corner:
    /// the centre of pixel (i, j) is ray(i + 0.5f, j + 0.5f).
    Ray ray(float x, float y) const;
    /// World-from-camera rotation: columns are right, up and back (-forward), as in a look-at.
    mat3 world_from_camera() const;
};

/// A camera from the classic-scene convention of the GLSL tutorial shader: the image-plane
/// distance is H / tan(fov/2) (H, not H/2), so the real vertical field of view is
/// 2 atan(0.5 tan(fov/2)). This returns the camera with that real field of view.
Camera camera_classic_convention(vec3 eye, vec3 target, vec3 up, float shader_fov_deg, int width,
                                 int height);

/// The camera for a picture of `size` pixels: a picture narrower than the camera's gets a
/// taller field of view, so it shows as much across (a window's stage of any shape).
Camera fill_camera(Camera c, ivec2 size);

}  // namespace kit

// Meshes as the vertex stage sees them: one stream of attributes per semantic, a triangle
// list of 32-bit indices, and the object-to-world matrix of the node that placed it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fx/source.h"
#include "scene/d3dx_math.h"

namespace fxr::scene {

// Vertex streams. An empty vector means the attribute is absent; the vertex stage then
// feeds D3D9's default (0, 0, 0, 1) for it. All present streams have `vertex_count()` items.
struct Mesh {
  std::string name;
  std::vector<Vec3> positions;   // POSITION0 (w = 1 is supplied by the vertex fetch)
  std::vector<Vec3> normals;     // NORMAL0
  std::vector<Vec4> tangents;    // TANGENT0 (w = +-1: handedness of the bitangent)
  std::vector<Vec3> binormals;   // BINORMAL0 (= cross(N, T.xyz) * T.w, generated with tangents)
  std::vector<float> texcoords0; // TEXCOORD0, 2 floats per vertex
  std::vector<float> texcoords1; // TEXCOORD1, 2 floats per vertex
  std::vector<Vec4> colors;      // COLOR0
  std::vector<Vec4> colors1;     // COLOR1 (the fixed-function specular colour)
  std::vector<uint32_t> indices; // triangle list, clockwise on screen = front (D3D9)

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

struct MeshInstance {
  Mesh mesh;
  Mat4 world = Mat4::identity();  // node transform (glTF: product of the node chain)
};

struct CameraDesc {  // a camera found in a scene file
  Mat4 view = Mat4::identity();
  float yfov = 0.785398163f;
  float znear = 0.1f, zfar = 100.0f;
  std::optional<float> aspect;
};

struct Scene {
  std::vector<MeshInstance> instances;
  std::optional<CameraDesc> camera;
};

// Loads a .gltf or .glb: every mesh primitive of the default scene (mode TRIANGLES, strips
// and fans converted to lists) with its node transform. Positions are used as they are (no
// axis conversion; see ../shared/peers/NOTES.md). On failure reports a diagnostic
// (code E6001 unreadable, E6002 malformed, E6003 unsupported) naming the file and returns
// std::nullopt; never crashes on malformed input (accessor bounds are checked).
std::optional<Scene> load_gltf(const std::string& path, fx::Diagnostics& diags);

// Built-in primitives like D3DX's (D3DXCreateSphere etc.), with normals, tangents and uvs,
// clockwise front faces as seen from outside through a left-handed camera.
Mesh make_sphere(float radius = 1.0f, int slices = 64, int stacks = 32);
Mesh make_torus(float inner_radius = 0.3f, float outer_radius = 0.65f, int sides = 48,
                int rings = 96);
Mesh make_box(float width = 1.5f, float height = 1.5f, float depth = 1.5f);
Mesh make_cylinder(float radius = 0.8f, float length = 2.0f, int slices = 48, int stacks = 1);
Mesh make_plane(float size = 2.0f, int divisions = 1);  // in the xz plane, facing +y
Mesh make_screen_quad();  // clip-space quad (-1..1, z = 0) for post-processing, uv (0,0) top-left
Mesh make_teapot();
// By name: "sphere", "torus", "box", "cylinder", "plane", "quad", "teapot"; nullopt if unknown.
std::optional<Mesh> make_primitive(const std::string& name);

// Generates per-vertex tangents and binormals from positions, normals and texcoords0
// (when texcoords are absent: any vector perpendicular to the normal).
void generate_tangents(Mesh& mesh);
// Generates smooth normals (area-weighted) when a mesh lacks them.
void generate_normals(Mesh& mesh);

}  // namespace fxr::scene

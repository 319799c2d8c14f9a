#include "Mesh/Decimation.h"

#include "Core/Errors.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <vector>

namespace tubular
{

namespace
{

struct Traits : public OpenMesh::DefaultTraits
{
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

} // namespace

TriangleMesh decimateMesh(const TriangleMesh& input, int targetFaces)
{
  if (targetFaces <= 0 || input.faceCount() <= targetFaces)
  {
    return input;
  }
  Mesh mesh;
  for (int v = 0; v < input.vertexCount(); ++v)
  {
    mesh.add_vertex(Mesh::Point(input.V(v, 0), input.V(v, 1), input.V(v, 2)));
  }
  for (int f = 0; f < input.faceCount(); ++f)
  {
    if (!mesh.add_face(mesh.vertex_handle(input.F(f, 0)), mesh.vertex_handle(input.F(f, 1)),
                       mesh.vertex_handle(input.F(f, 2)))
             .is_valid())
    {
      throw TopologyError("the surface is not a manifold (face " + std::to_string(f) +
                          " cannot be added to a half-edge mesh); it cannot be decimated");
    }
  }
  mesh.update_face_normals();

  OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle normals;
  OpenMesh::Decimater::ModAspectRatioT<Mesh>::Handle aspect;
  decimater.add(quadric);
  decimater.add(normals);
  decimater.add(aspect);
  decimater.module(quadric).unset_max_err();
  decimater.module(normals).set_max_normal_deviation(45.0);
  decimater.module(aspect).set_aspect_ratio(8.0);
  decimater.module(aspect).set_binary(true);
  decimater.initialize();
  decimater.decimate_to_faces(0, static_cast<size_t>(targetFaces));
  mesh.garbage_collection();

  TriangleMesh result;
  result.V.resize(static_cast<Eigen::Index>(mesh.n_vertices()), 3);
  for (const auto v : mesh.vertices())
  {
    const Mesh::Point& p = mesh.point(v);
    result.V.row(v.idx()) << p[0], p[1], p[2];
  }
  result.F.resize(static_cast<Eigen::Index>(mesh.n_faces()), 3);
  for (const auto f : mesh.faces())
  {
    int k = 0;
    for (const auto v : mesh.fv_range(f))
    {
      result.F(f.idx(), k++) = v.idx();
    }
  }
  return result;
}

} // namespace tubular

#pragma once

/// Names of the arrays and field values one module leaves on a node for the next. Defined here
/// once; modules use these constants, never the literals.
namespace tubular::arrays
{

/// Point array, 2 components: angle in [0, 2*pi) and axial coordinate in [0, h].
inline constexpr const char* CylindricalCoordinates = "CylindricalCoordinates";
/// Point array: the index of each vertex in the model the parameterization was computed from.
inline constexpr const char* InputVertexId = "InputVertexId";
/// Field data, 1 value: the length h of the cylinder.
inline constexpr const char* CylinderLength = "CylinderLength";
/// Field data, 1 string: the method that made the map ("conformal", "haker").
inline constexpr const char* ParameterizationMethod = "ParameterizationMethod";
/// Cell arrays (per triangle) and field data (area-weighted totals) of the four distortions.
inline constexpr const char* DistortionDirichlet = "DistortionDirichlet";
inline constexpr const char* DistortionStretch = "DistortionStretch";
inline constexpr const char* DistortionArea = "DistortionArea";
inline constexpr const char* DistortionAngle = "DistortionAngle";
/// Field data: number of triangles reversed in the parameter domain, and of ears flipped.
inline constexpr const char* FlippedTriangleCount = "FlippedTriangleCount";
inline constexpr const char* FlippedEarCount = "FlippedEarCount";
/// Texture coordinates of the display copy: (angle / 2*pi, axial / 2*pi), so a square texture
/// tile covers one turn by the same axial distance.
inline constexpr const char* TextureCoordinates = "TextureCoordinates";

/// Point arrays of a flat (unfolded) model: the surface point each flat vertex stands for (RAS
/// mm) and the surface's outward normal there.
inline constexpr const char* SurfacePosition = "SurfacePosition";
inline constexpr const char* SurfaceNormal = "SurfaceNormal";
/// Field data of a flat model: millimetres per parameter unit (1 when not scaled).
inline constexpr const char* FlatScale = "FlatScale";

} // namespace tubular::arrays

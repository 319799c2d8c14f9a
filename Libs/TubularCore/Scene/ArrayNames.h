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
/// Field data, 1 string, on a model made from a repaired surface: what was repaired and how far
/// the repaired surface lies from the input (absent when nothing was repaired).
inline constexpr const char* SurfaceRepair = "SurfaceRepair";
/// Texture coordinates of the display copy: (angle / 2*pi, axial / 2*pi), so a square texture
/// tile covers one turn by the same axial distance.
inline constexpr const char* TextureCoordinates = "TextureCoordinates";

/// Point arrays of a flat (unfolded) model: the surface point each flat vertex stands for (mm,
/// RAS in the scene, the file's SPACE in a file) and the surface's outward normal there.
inline constexpr const char* SurfacePosition = "SurfacePosition";
inline constexpr const char* SurfaceNormal = "SurfaceNormal";
/// Field data of a flat model: millimetres per parameter unit (1 when not scaled).
inline constexpr const char* FlatScale = "FlatScale";
/// Field data of a flat model that shows several strips side by side (segments of a collapsed
/// colon, or a colon cut into pieces): 9 components per strip, in layout order: segment (1, 2,
/// ...), offset x and y and scale (the strip's (angle, axial) lies at offset + scale * (angle,
/// axial - from), in plane units = the model's coordinates / FlatScale), from, to, the segment's
/// cylinder length h, and its samples in the centreline (first, count). CylindricalCoordinates
/// then hold each vertex's own (angle, axial); the cell array Strip (1, 2, ...) each face's strip.
inline constexpr const char* FlatStrips = "FlatStrips";
inline constexpr const char* Strip = "Strip";

/// Point arrays of a shape model (TubularSSM's model.vtp): mode j as a displacement of each
/// landmark, in mm at one standard deviation, named "Mode1", "Mode2", ... Like every vector
/// array, they turn with the points between RAS and LPS in files (IO/MeshIO).
inline constexpr const char* ModePrefix = "Mode";
/// Field data of a shape model: mode variances (mm^2 of the 3 n_p-vector) and per landmark,
/// the subjects' coefficients (units of sqrt(lambda)), their ids, groups, sides and pairs.
inline constexpr const char* Variances = "Variances";
inline constexpr const char* VariancesPerLandmark = "VariancesPerLandmark";
inline constexpr const char* SubjectCoefficients = "SubjectCoefficients";
inline constexpr const char* SubjectIds = "SubjectIds";
inline constexpr const char* Groups = "Groups";
inline constexpr const char* Sides = "Sides";
inline constexpr const char* Pairs = "Pairs";
/// Field data of a model built with Procrustes scaling: each subject's centroid size (mm, RMS
/// distance of its landmarks to their centroid) and the factor its landmarks were scaled by
/// (about their centroid) before the modes were computed. Absent: no scaling.
inline constexpr const char* SubjectCentroidSizes = "SubjectCentroidSizes";
inline constexpr const char* SubjectScales = "SubjectScales";
/// Field data of a corresponded subject: the 4 x 4 row-major matrix from its input coordinates
/// to the model frame.
inline constexpr const char* SubjectToModel = "SubjectToModel";
} // namespace tubular::arrays

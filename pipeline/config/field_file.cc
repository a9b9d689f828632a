#include "pipeline/config/field_file.h"

#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"

namespace fleetmap::pipeline {
namespace {

LatLonRing RingOf(const OGRLinearRing& r) {
  LatLonRing ring;
  for (int i = 0; i < r.getNumPoints(); ++i) {
    ring.push_back({r.getY(i), r.getX(i)});
  }
  if (ring.size() > 1 && ring.front().lat_deg == ring.back().lat_deg &&
      ring.front().lon_deg == ring.back().lon_deg) {
    ring.pop_back();
  }
  return ring;
}

std::string FieldOr(OGRFeature& f, const char* name, const std::string& dflt) {
  const int i = f.GetFieldIndex(name);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return dflt;
  return f.GetFieldAsString(i);
}

struct RawPolygon {
  std::string name;
  std::string role;
  const OGRPolygon* polygon;
};

// The open options that keep a driver from writing beside the user's file
// (GML's .gfs schema cache; SQLite's -wal and -shm for a GeoPackage in WAL
// mode), by the driver that will read it. Other drivers write nothing.
CPLStringList OpenOptionsThatWriteNothing(const std::string& file) {
  static const std::map<std::string, std::vector<const char*>> kByDriver = {
      {"GML", {"WRITE_GFS=NO"}},
      {"GPKG", {"IMMUTABLE=YES"}},
  };
  CPLStringList options;
  GDALDriverH driver = GDALIdentifyDriverEx(file.c_str(), GDAL_OF_VECTOR, nullptr, nullptr);
  if (!driver) return options;
  const auto it = kByDriver.find(GDALGetDriverShortName(driver));
  if (it != kByDriver.end()) {
    for (const char* o : it->second) options.AddString(o);
  }
  return options;
}

// The file as an OGR vector dataset; an error naming it when it is none.
std::unique_ptr<GDALDataset> OpenVector(const std::filesystem::path& path) {
  GDALAllRegister();
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error(ErrorSource::kConfig, file + ": field file does not exist");
  }
  RequireInputFile(path, kMaxFieldFileBytes, "the field file", ErrorSource::kConfig);
  const CPLStringList options = OpenOptionsThatWriteNothing(file);
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpenEx(
      file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, options.List(), nullptr)));
  if (!ds) {
    throw Error(ErrorSource::kConfig, file +
                              ": not a vector file OGR can read (expected "
                              "GeoJSON, KML or GeoPackage): " +
                              CPLGetLastErrorMsg());
  }
  return ds;
}

// A feature's parts: points are sites, polygons the field or its zones, at
// any depth of a collection (a KML MultiGeometry, a GeoJSON
// GeometryCollection).
void CollectParts(const OGRGeometry* geom, const std::string& name, const std::string& role,
                  std::vector<FieldFileContents::Point>* sites,
                  std::vector<RawPolygon>* polygons) {
  std::vector<const OGRGeometry*> todo{geom};
  while (!todo.empty()) {
    const OGRGeometry* part = todo.back();
    todo.pop_back();
    const auto type = wkbFlatten(part->getGeometryType());
    if (type == wkbPoint) {
      const OGRPoint* p = part->toPoint();
      sites->push_back({name.empty() ? "site" + std::to_string(sites->size() + 1) : name,
                        {p->getY(), p->getX()}});
    } else if (type == wkbPolygon) {
      // An empty polygon (a KML <Polygon/>) has no exterior ring at all.
      const OGRPolygon* p = part->toPolygon();
      if (!p->IsEmpty() && p->getExteriorRing()) polygons->push_back({name, role, p});
    } else if (OGR_GT_IsSubClassOf(type, wkbGeometryCollection)) {
      const OGRGeometryCollection* c = part->toGeometryCollection();
      for (int i = c->getNumGeometries() - 1; i >= 0; --i) todo.push_back(c->getGeometryRef(i));
    }
  }
}

// Every feature of the layers asked for (all, or `layer`), in WGS84: its
// sites and polygons; `keep` owns the geometries the polygons point into.
void CollectFeatures(GDALDataset& ds, const std::string& file, const std::string& layer,
                     std::vector<FieldFileContents::Point>* sites,
                     std::vector<RawPolygon>* polygons,
                     std::vector<std::unique_ptr<OGRGeometry>>* keep) {
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  int layers_seen = 0;
  for (OGRLayer* l : ds.GetLayers()) {
    if (!layer.empty() && layer != l->GetName()) continue;
    ++layers_seen;
    for (auto& feature : *l) {
      OGRGeometry* g = feature->GetGeometryRef();
      if (!g) continue;
      std::unique_ptr<OGRGeometry> geom(g->clone());
      const OGRSpatialReference* srs = geom->getSpatialReference();
      if (srs && !srs->IsSame(&wgs84) && geom->transformTo(&wgs84) != OGRERR_NONE) {
        throw Error(ErrorSource::kConfig, file + ": cannot reproject a feature of layer '" + l->GetName() +
                                  "' to WGS84");
      }
      std::string role = FieldOr(*feature, "role", "");
      if (role.empty() && FieldOr(*feature, "no_fly", "") == "1") role = "no_fly";
      CollectParts(geom.get(), FieldOr(*feature, "name", ""), role, sites, polygons);
      keep->push_back(std::move(geom));
    }
  }
  if (!layer.empty() && layers_seen == 0) {
    throw Error(ErrorSource::kConfig, file + ": has no layer named '" + layer + "'");
  }
}

// The boundary: the polygon named `feature_name`, else the one whose role
// is `boundary`, else the first that is not a no-fly zone.
const RawPolygon* ChooseBoundary(const std::vector<RawPolygon>& polygons,
                                 const std::string& feature_name, const std::string& file) {
  const RawPolygon* boundary = nullptr;
  if (!feature_name.empty()) {
    std::string names;
    for (const RawPolygon& p : polygons) {
      if (p.name == feature_name && !boundary) boundary = &p;
      if (!p.name.empty()) names += (names.empty() ? "'" : ", '") + p.name + "'";
    }
    if (!boundary) {
      throw Error(ErrorSource::kConfig, file + ": has no polygon named '" + feature_name + "' (field.feature)" +
                                (names.empty() ? "" : "; its polygons are " + names));
    }
  }
  for (const RawPolygon& p : polygons) {
    if (!boundary && p.role == "boundary") boundary = &p;
  }
  for (const RawPolygon& p : polygons) {
    if (!boundary && p.role != "no_fly") boundary = &p;
  }
  if (!boundary) {
    throw Error(ErrorSource::kConfig, file + ": holds no polygon to use as the field "
                                 "boundary");
  }
  return boundary;
}

// Polygons without a role that do not touch the boundary are other fields,
// not no-fly zones: an error listing them unless field.feature chose one.
std::vector<const RawPolygon*> OtherFields(const std::vector<RawPolygon>& polygons,
                                           const RawPolygon* boundary,
                                           const std::string& feature_name,
                                           const std::string& file) {
  std::vector<const RawPolygon*> apart;
  for (const RawPolygon& p : polygons) {
    if (&p != boundary && p.role.empty() && !p.polygon->Intersects(boundary->polygon)) {
      apart.push_back(&p);
    }
  }
  if (!apart.empty() && feature_name.empty()) {
    std::string names = "'" + (boundary->name.empty() ? std::string("(unnamed)") : boundary->name) + "'";
    for (const RawPolygon* p : apart) {
      names += ", '" + (p->name.empty() ? std::string("(unnamed)") : p->name) + "'";
    }
    throw Error(ErrorSource::kConfig, file + ": holds " + std::to_string(apart.size() + 1) +
                              " separate fields (" + names +
                              "); say which to survey with field.feature: NAME, or give it "
                              "the property role: boundary");
  }
  return apart;
}

// Without a CRS (a Shapefile without its .prj) OGR hands over projected
// metres as they are: they are no latitudes and longitudes.
void RequireDegrees(const LatLonRing& ring, const std::string& file) {
  for (const mission::LatLon& p : ring) {
    if (std::abs(p.lat_deg) > 90 || std::abs(p.lon_deg) > 180 || !std::isfinite(p.lat_deg) ||
        !std::isfinite(p.lon_deg)) {
      throw Error(ErrorSource::kConfig, file + ": its coordinates, such as (" + std::to_string(p.lon_deg) +
                                ", " + std::to_string(p.lat_deg) +
                                "), are not longitude and latitude in degrees, and the file says "
                                "no other CRS (a Shapefile without its .prj?); add the .prj, or "
                                "save the field as WGS84 (EPSG:4326)");
    }
  }
}

}  // namespace

FieldFileContents ReadFieldFile(const std::filesystem::path& path, const std::string& layer,
                                const std::string& feature_name) {
  const std::string file = path.string();
  std::unique_ptr<GDALDataset> ds = OpenVector(path);
  FieldFileContents out;
  std::vector<std::unique_ptr<OGRGeometry>> keep;
  std::vector<RawPolygon> polygons;
  CollectFeatures(*ds, file, layer, &out.sites, &polygons, &keep);
  const RawPolygon* boundary = ChooseBoundary(polygons, feature_name, file);
  const std::vector<const RawPolygon*> apart = OtherFields(polygons, boundary, feature_name, file);
  out.name = boundary->name;
  out.boundary = RingOf(*boundary->polygon->getExteriorRing());
  RequireDegrees(out.boundary, file);
  for (int i = 0; i < boundary->polygon->getNumInteriorRings(); ++i) {
    out.no_fly.push_back({"hole " + std::to_string(i + 1),
                          RingOf(*boundary->polygon->getInteriorRing(i))});
  }
  int unnamed = 0;
  for (const RawPolygon& p : polygons) {
    if (&p == boundary || std::find(apart.begin(), apart.end(), &p) != apart.end()) continue;
    out.no_fly.push_back(
        {p.name.empty() ? "zone " + std::to_string(++unnamed) : p.name,
         RingOf(*p.polygon->getExteriorRing())});
  }
  return out;
}

}  // namespace fleetmap::pipeline

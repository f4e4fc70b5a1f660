#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "scenes.h"
#include "vantage/sim/coverage.h"
#include "vantage/sim/mesh.h"
#include "vantage/sim/objects.h"
#include "vantage/sim/range_simulator.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

// The procedural box written in each format by hand, to check what the loader reads back.
void WriteObj(const Mesh& mesh, const std::string& path) {
  std::ofstream out(path);
  for (const auto& v : mesh.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles) {
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
}
void WriteOff(const Mesh& mesh, const std::string& path) {
  std::ofstream out(path);
  out << "OFF\n" << mesh.vertices.size() << " " << mesh.triangles.size() << " 0\n";
  for (const auto& v : mesh.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}
void WritePly(const Mesh& mesh, const std::string& path, bool binary) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\n"
      << "property float z\nelement face " << mesh.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices) {
    if (binary) {
      out.write(reinterpret_cast<const char*>(v.data()), 12);
    } else {
      out << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
  }
  for (const auto& t : mesh.triangles) {
    if (binary) {
      const unsigned char three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(t.data()), 12);
    } else {
      out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    }
  }
}
void WriteStl(const Mesh& mesh, const std::string& path, bool binary) {
  std::ofstream out(path, std::ios::binary);
  if (binary) {
    char header[80] = "vantage test";
    out.write(header, 80);
    const auto count = std::uint32_t(mesh.triangles.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : mesh.triangles) {
      const float normal[3] = {0, 0, 0};
      out.write(reinterpret_cast<const char*>(normal), 12);
      for (int c = 0; c < 3; ++c)
        out.write(reinterpret_cast<const char*>(mesh.vertices[t[c]].data()), 12);
      const std::uint16_t attributes = 0;
      out.write(reinterpret_cast<const char*>(&attributes), 2);
    }
    return;
  }
  out << "solid box\n";
  for (const auto& t : mesh.triangles) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const auto& v = mesh.vertices[t[c]];
      out << "vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid box\n";
}

TEST(LoadMesh, ReadsEveryFormat) {
  const Mesh box = MakeBox(Vec3(0.4, 0.2, 0.1));
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> files = {
      {"box.obj", [&](const std::string& p) { WriteObj(box, p); }},
      {"box.off", [&](const std::string& p) { WriteOff(box, p); }},
      {"box_ascii.ply", [&](const std::string& p) { WritePly(box, p, false); }},
      {"box_binary.ply", [&](const std::string& p) { WritePly(box, p, true); }},
      {"box_ascii.stl", [&](const std::string& p) { WriteStl(box, p, false); }},
      {"box_binary.stl", [&](const std::string& p) { WriteStl(box, p, true); }}};
  for (const auto& [name, write] : files) {
    const std::string path = TempPath(name);
    write(path);
    const StatusOr<Mesh> mesh = LoadMesh(path);
    ASSERT_TRUE(mesh.ok()) << name << ": " << mesh.status().ToString();
    EXPECT_EQ(mesh->triangles.size(), 12u) << name;
    EXPECT_NEAR(mesh->Area(), box.Area(), 1e-6) << name;
    EXPECT_TRUE(mesh->Bounds().max.isApprox(Vec3(0.2, 0.1, 0.05), 1e-6)) << name;
  }
}

TEST(LoadMesh, MissingAndUnreadableFilesAreClearErrors) {
  const Status missing = LoadMesh(TempPath("nothing_here.ply")).status();
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("does not exist"));
  const std::string garbage = TempPath("garbage.xyzw");
  std::ofstream(garbage) << "this is not a mesh\n";
  const Status unreadable = LoadMesh(garbage).status();
  EXPECT_EQ(unreadable.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(unreadable.message(), HasSubstr("cannot read mesh"));
}

TEST(Objects, NamedObjectsLoadCentredAndScaled) {
  for (const std::string& name : ObjectNames()) {
    const StatusOr<Mesh> mesh = LoadObject(name, 0.4);
    ASSERT_TRUE(mesh.ok()) << name << ": " << mesh.status().ToString();
    const Box bounds = mesh->Bounds();
    EXPECT_NEAR(bounds.Size().maxCoeff(), 0.4, 1e-5) << name;
    EXPECT_LT(bounds.Center().norm(), 1e-5) << name;
  }
  EXPECT_EQ(LoadObject("no_such_object.obj", 0.4).status().code(), StatusCode::kNotFound);
}

TEST(RangeSimulator, DepthOfAPlaneIsAnalytic) {
  const RangeSimulator simulator(MakePlane(10.0));
  const Sensor sensor(SensorConfig{40, 30, 60, 45, 0.1, 3.0});
  const Pose pose = LookAt(Vec3(0.3, -0.2, 1.5), Vec3(0.3, -0.2, 0));
  const SimulatedScan scan = simulator.Scan(sensor, pose);
  ASSERT_EQ(scan.points.size(), sensor.rays().size());
  EXPECT_TRUE(scan.no_returns.empty());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    // Range along ray r to the plane 1.5 m below: 1.5 / cos(angle to the optical axis).
    const Vec3& ray = sensor.rays()[i];
    EXPECT_NEAR(scan.points[i].norm(), 1.5 / ray.z(), 1e-5);
    EXPECT_NEAR((pose * scan.points[i]).z(), 0.0, 1e-5);
  }
}

TEST(RangeSimulator, DepthOfASphereIsAnalytic) {
  const RangeSimulator simulator(MakeSphere(0.2, 5));
  const Sensor sensor(SensorConfig{64, 48, 40, 30, 0.1, 3.0});
  const Pose pose = LookAt(Vec3(0.9, 0.3, 0.2), Vec3::Zero());
  const SimulatedScan scan = simulator.Scan(sensor, pose);
  ASSERT_GT(scan.points.size(), 200u);
  EXPECT_EQ(scan.points.size() + scan.no_returns.size(), sensor.rays().size());
  for (const Vec3& point : scan.points) {
    const Vec3 direction = pose.linear() * point.normalized();
    const auto exact = test::RaySphere(pose.translation(), direction, Vec3::Zero(), 0.2);
    ASSERT_TRUE(exact.has_value());
    // Every hit lies on the sphere, up to the icosphere's sagitta (< 0.1 mm) inside it.
    const Vec3 world = pose * point;
    EXPECT_NEAR(world.norm(), 0.2 - 4e-5, 6e-5);
    // Away from grazing incidence, where the sagitta is not magnified, the range is exact.
    const double incidence = std::acos(-direction.dot(world.normalized()));
    if (incidence < M_PI / 4) {
      EXPECT_NEAR(point.norm(), *exact, 1e-4);
    }
  }
}

TEST(RangeSimulator, AMissGivesNoPointAndRangeLimitsApply) {
  const RangeSimulator simulator(MakeSphere(0.2, 3));
  const Sensor sensor(SensorConfig{16, 12, 40, 30, 0.1, 3.0});
  const SimulatedScan away = simulator.Scan(sensor, LookAt(Vec3(1, 0, 0), Vec3(2, 0, 0)));
  EXPECT_TRUE(away.points.empty());
  EXPECT_EQ(away.no_returns.size(), sensor.rays().size());
  const Sensor short_range(SensorConfig{16, 12, 40, 30, 0.1, 0.5});
  EXPECT_TRUE(simulator.Scan(short_range, LookAt(Vec3(1, 0, 0), Vec3::Zero())).points.empty());
}

TEST(RangeSimulator, NoiseIsGaussianAndSeeded) {
  const RangeSimulator simulator(MakePlane(10.0));
  const Sensor sensor(SensorConfig{160, 120, 60, 45, 0.1, 3.0});
  const Pose pose = LookAt(Vec3(0, 0, 1), Vec3::Zero());
  const NoiseConfig noise{0.01, 7};
  const SimulatedScan a = simulator.Scan(sensor, pose, noise, 3);
  const SimulatedScan b = simulator.Scan(sensor, pose, noise, 3);
  const SimulatedScan c = simulator.Scan(sensor, pose, noise, 4);
  double sum = 0, sum_squares = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const double error = a.points[i].norm() - 1.0 / sensor.rays()[i].z();
    sum += error;
    sum_squares += error * error;
    EXPECT_EQ(a.points[i], b.points[i]);
  }
  const double n = double(a.points.size());
  EXPECT_NEAR(sum / n, 0.0, 5e-4);
  EXPECT_NEAR(std::sqrt(sum_squares / n), 0.01, 5e-4);
  EXPECT_NE(a.points[0], c.points[0]);
}

TEST(Coverage, SamplesAreOnTheSurfaceAndSeeded) {
  const Mesh sphere = MakeSphere(0.3, 4);
  const std::vector<Vec3> a = SampleSurface(sphere, 2000, 5);
  ASSERT_EQ(a.size(), 2000u);
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : a) {
    EXPECT_NEAR(p.norm(), 0.3, 1e-3);
    mean += p / 2000.0;
  }
  EXPECT_LT(mean.norm(), 0.02);  // spread evenly
  EXPECT_EQ(SampleSurface(sphere, 2000, 5), a);
  EXPECT_DOUBLE_EQ(Coverage(a, {}, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(Coverage(a, a, 1e-9), 1.0);
  EXPECT_DOUBLE_EQ(Coverage(a, {Vec3(0, 0, 0)}, 0.29), 0.0);
}

// Scans of a sphere into a 1 cm model; coverage against the occupied voxel centres.
double SphereCoverage(const std::vector<Vec3>& eyes) {
  const double radius = 0.15;
  const Mesh sphere = MakeSphere(radius, 5);
  const RangeSimulator simulator(sphere);
  const Sensor sensor(SensorConfig{160, 120, 58, 45, 0.1, 3.0});
  PartialModel model = test::MakeModel(0.01, Box{Vec3::Constant(-0.2), Vec3::Constant(0.2)});
  for (const Vec3& eye : eyes) {
    const Pose pose = LookAt(eye, Vec3::Zero());
    std::vector<Vec3> points;
    for (const Vec3& p : simulator.Scan(sensor, pose).points) points.push_back(pose * p);
    EXPECT_TRUE(model.Integrate(points, pose.translation(), 3.0).ok());
  }
  std::vector<Vec3> occupied;
  for (const VoxelKey& key : model.VoxelsOfClass(VoxelClass::kOccupied)) {
    occupied.push_back(model.CenterOf(key));
  }
  return Coverage(SampleSurface(sphere, 20000, 1), occupied, 0.01);
}

TEST(Coverage, SamplesNearAPointAreThoseWithinTheTolerance) {
  const std::vector<Vec3> samples = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0)};
  const std::vector<Vec3> points = {Vec3(0, 0, 0.005), Vec3(1, 0.02, 0)};
  const std::vector<Vec3> near = SamplesNear(samples, points, 0.01);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0], Vec3(0, 0, 0));
  EXPECT_EQ(SamplesNear(samples, points, 0.03).size(), 2u);
  EXPECT_TRUE(SamplesNear(samples, {}, 1.0).empty());
  EXPECT_DOUBLE_EQ(Coverage(samples, points, 0.03), 2.0 / 3.0);
}

TEST(Coverage, OneViewOfASphereCoversItsVisibleCap) {
  // From distance d a sphere of radius r shows the cap of area fraction (1 - r/d) / 2.
  const double visible = (1.0 - 0.15 / 0.8) / 2.0;
  const double coverage = SphereCoverage({Vec3(0.8, 0, 0)});
  EXPECT_NEAR(coverage, visible, 0.04);
  EXPECT_LT(coverage, visible + 0.02);
}

TEST(Coverage, ScansFromAllAroundCoverTheWholeSphere) {
  std::vector<Vec3> eyes;
  for (const Vec3& d :
       {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1),
        Vec3(1, 1, 1), Vec3(-1, -1, -1), Vec3(1, -1, 1), Vec3(-1, 1, -1), Vec3(-1, 1, 1),
        Vec3(1, -1, -1), Vec3(1, 1, -1), Vec3(-1, -1, 1)}) {
    eyes.push_back(0.8 * d.normalized());
  }
  EXPECT_GT(SphereCoverage(eyes), 0.99);
}

}  // namespace
}  // namespace vantage::sim

// The XDMF output opened by ParaView's own XDMF 3 reader (Xdmf3ReaderS, run in pvbatch): the
// time steps, the point count and arrays of every frame (an empty frame included), values of
// one particle, and the wall mesh's cell count and integrated area. Skipped when pvbatch is not
// installed (tests/support/pvbatch.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/particle_frame_writer.hpp"
#include "io/wall_mesh.hpp"
#include "support/cli_run.hpp"
#include "support/pvbatch.hpp"

namespace fs = std::filesystem;
using tumble::core::Vec3;

namespace {

const char* script = R"py(
import sys
from paraview.simple import Xdmf3ReaderS, IntegrateVariables
from paraview import servermanager as sm
r = Xdmf3ReaderS(FileName=[sys.argv[1]])
r.UpdatePipelineInformation()
times = list(r.TimestepValues)
print("TIMES", len(times), " ".join(repr(t) for t in times))
for t in times:
    r.UpdatePipeline(t)
    d = sm.Fetch(r)
    pd = d.GetPointData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    print("FRAME", repr(t), d.GetNumberOfPoints(), d.GetNumberOfCells(), ",".join(names) or "-")
    if d.GetNumberOfPoints() > 1:
        v = pd.GetArray("velocity")
        radius = pd.GetArray("radius").GetValue(1)
        print("P1", " ".join(repr(x) for x in d.GetPoint(1)), repr(radius),
              " ".join(repr(x) for x in v.GetTuple3(1)), int(pd.GetArray("id").GetValue(1)),
              v.GetNumberOfComponents())
w = Xdmf3ReaderS(FileName=[sys.argv[2]])
w.UpdatePipeline()
d = sm.Fetch(w)
iv = IntegrateVariables(Input=w)
iv.UpdatePipeline()
area = sm.Fetch(iv).GetCellData().GetArray("Area").GetValue(0)
cd = d.GetCellData()
names = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
print("WALLS", d.GetNumberOfCells(), d.GetNumberOfPoints(), repr(area), ",".join(names))
print("DONE", "ok")
)py";

}  // namespace

TEST(ParaViewReader, OpensParticleFramesAndWalls) {
  TUMBLE_SKIP_WITHOUT_PARAVIEW(tumble::test::pvbatch_missing());
  const fs::path dir = fs::path(TUMBLE_TEST_TMP) / "io_paraview";
  fs::remove_all(dir);
  tumble::io::ParticleFrameWriter writer(dir);
  const double times[] = {0.0, 0.125, 1.0 / 3.0};
  const std::size_t counts[] = {5, 0, 3};
  for (int k = 0; k < 3; ++k) {
    tumble::dem::ParticleSet p;
    for (std::size_t i = 0; i < counts[k]; ++i) {
      const double s = static_cast<double>(i) + k;
      p.add(static_cast<std::int64_t>(100 + i), {s / 3, 0.5, 0.25}, 0.01 * (1 + s), 0, 2500.0,
            {s, -s / 7, 1e-3});
    }
    writer.write(times[k], p);
  }
  // Box [0,1]^3 as six planes, plus a cylinder R = 0.25 along z: area 6 + n 2R sin(pi/n) * 1.
  tumble::dem::DemParams params;
  params.domain_max = {1, 1, 1};
  std::vector<tumble::dem::WallSurface> walls;
  for (int k = 0; k < 6; ++k) {
    tumble::dem::WallSurface w;
    w.point = (k % 2) ? Vec3{1, 1, 1} : Vec3{0, 0, 0};
    w.direction = {};
    w.direction[k / 2] = (k % 2) ? -1.0 : 1.0;
    walls.push_back(w);
  }
  tumble::dem::WallSurface cyl;
  cyl.kind = tumble::dem::SurfaceKind::cylinder;
  cyl.point = {0.5, 0.5, 0};
  cyl.radius = 0.25;
  walls.push_back(cyl);
  const auto mesh = tumble::io::triangulate_walls(walls, params, 48);
  ASSERT_TRUE(tumble::io::write_walls(dir, mesh, walls));

  const fs::path py = dir / "check.py";
  std::ofstream(py) << script;
  const std::string out = tumble::test::run_pvbatch(py, {writer.xdmf_path(), dir / "walls.xdmf"});
  TUMBLE_SKIP_WITHOUT_PARAVIEW(tumble::test::paraview_module_missing(out));
  ASSERT_EQ(tumble::test::prefixed_lines(out, "DONE").size(), 1u) << out;

  const auto t = tumble::test::prefixed_lines(out, "TIMES");
  ASSERT_EQ(t.size(), 1u);
  std::istringstream ts(t[0]);
  std::size_t nt = 0;
  ts >> nt;
  ASSERT_EQ(nt, 3u);
  for (double want : times) {
    double got = 0;
    ts >> got;
    EXPECT_EQ(got, want);  // Python repr round-trips doubles
  }
  const auto frames = tumble::test::prefixed_lines(out, "FRAME");
  ASSERT_EQ(frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    std::istringstream fs_(frames[k]);
    double time = 0;
    std::size_t points = 0, cells = 0;
    std::string arrays;
    fs_ >> time >> points >> cells >> arrays;
    EXPECT_EQ(points, counts[k]);
    EXPECT_EQ(cells, counts[k]);  // one Polyvertex cell per particle
    EXPECT_EQ(arrays, counts[k] ? "contacts,force,id,material,omega,radius,velocity" : "-");
  }
  // Particle 1 of frames 0 and 2 (s = 1 and s = 3), doubles exactly as written.
  const auto p1 = tumble::test::prefixed_lines(out, "P1");
  ASSERT_EQ(p1.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    const double s = j == 0 ? 1.0 : 3.0;
    std::istringstream ps(p1[j]);
    double x, y, z, r, vx, vy, vz;
    long id;
    int comps;
    ps >> x >> y >> z >> r >> vx >> vy >> vz >> id >> comps;
    EXPECT_EQ(x, s / 3);
    EXPECT_EQ(y, 0.5);
    EXPECT_EQ(z, 0.25);
    EXPECT_EQ(r, 0.01 * (1 + s));
    EXPECT_EQ(vx, s);
    EXPECT_EQ(vy, -s / 7);
    EXPECT_EQ(vz, 1e-3);
    EXPECT_EQ(id, 101);
    EXPECT_EQ(comps, 3);
  }
  const auto w = tumble::test::prefixed_lines(out, "WALLS");
  ASSERT_EQ(w.size(), 1u);
  std::istringstream ws(w[0]);
  std::size_t cells = 0, points = 0;
  double area = 0;
  std::string arrays;
  ws >> cells >> points >> area >> arrays;
  EXPECT_EQ(cells, mesh.triangles.size());
  EXPECT_EQ(points, mesh.vertices.size());
  const double exact = 6.0 + 48 * 2 * 0.25 * std::sin(std::numbers::pi / 48) * 1.0;
  EXPECT_NEAR(area, exact, 1e-12 * exact);  // ParaView sums triangle areas: round-off only
  EXPECT_EQ(arrays, "material,normal,surface,velocity,wall_index");
}

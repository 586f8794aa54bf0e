// MuJoCo's renderer on the same machine, for agrl's render figures: the
// paper's arm (MuJoCo imports the URDF with its primitive geoms; agrl draws
// the same primitives plus two small meshes) over a table with three disks,
// 640 x 480 offscreen through OSMesa (llvmpipe), a shadow-casting light
// with a 1024 shadow map and 4x multisampling, as media_bench's
// BM_RenderOnly/480/1024; then the pixels read back, as agrl's frames are.
// Built when libmujoco-dev is installed (scripts/deps.sh bench). For one
// core: LP_NUM_THREADS=1 build/bench/mujoco_bench.

#include <GL/osmesa.h>
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The URDF through MuJoCo's importer, then the table, the disks, the light
// and the quality settings added to its MJCF.
mjModel* PaperScene() {
  char err[1000] = "";
  const std::string urdf =
      std::string(AGRL_SOURCE_DIR) + "/assets/robots/baxter_arm/baxter_arm.urdf";
  mjModel* arm = mj_loadXML(urdf.c_str(), nullptr, err, sizeof err);
  if (arm == nullptr) {
    std::fprintf(stderr, "mujoco_bench: %s: %s\n", urdf.c_str(), err);
    return nullptr;
  }
  const std::string tmp = "/tmp/agrl_mujoco_bench_" + std::to_string(getpid()) + ".xml";
  mj_saveLastXML(tmp.c_str(), arm, err, sizeof err);
  mj_deleteModel(arm);
  std::string xml = ReadAll(tmp);
  const std::string visual =
      "<visual><quality shadowsize=\"1024\" offsamples=\"4\"/>"
      "<global offwidth=\"640\" offheight=\"480\" fovy=\"40\"/></visual>";
  xml.insert(xml.find('>', xml.find("<mujoco")) + 1, visual);
  const std::string world =
      "<light directional=\"true\" castshadow=\"true\" pos=\"0 0 3\" dir=\"-0.45 0.35 -1\"/>"
      "<geom type=\"plane\" size=\"4 4 0.1\" pos=\"0 0 -0.75\" rgba=\"0.5 0.5 0.5 1\"/>"
      "<geom type=\"box\" size=\"0.6 0.8 0.02\" pos=\"0.75 0.1 -0.02\" rgba=\"0.6 0.45 0.3 1\"/>"
      "<geom type=\"cylinder\" size=\"0.05 0.002\" pos=\"0.6 0.0 0.002\" rgba=\"0.8 0.06 0.05 1\"/>"
      "<geom type=\"cylinder\" size=\"0.05 0.002\" pos=\"0.7 0.2 0.002\" rgba=\"0.05 0.55 0.1 1\"/>"
      "<geom type=\"cylinder\" size=\"0.05 0.002\" pos=\"0.8 0.35 0.002\" rgba=\"0.04 0.12 0.8 "
      "1\"/>";
  xml.insert(xml.find("<worldbody>") + 11, world);
  std::ofstream(tmp) << xml;
  mjModel* m = mj_loadXML(tmp.c_str(), nullptr, err, sizeof err);
  std::remove(tmp.c_str());
  if (m == nullptr) std::fprintf(stderr, "mujoco_bench: the scene: %s\n", err);
  return m;
}

void BM_MujocoRender(benchmark::State& state) {
  const int w = 640, h = 480;
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  std::vector<unsigned char> buffer(static_cast<size_t>(w) * h * 4);
  if (ctx == nullptr || !OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h)) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  mjModel* m = PaperScene();
  if (m == nullptr) {
    state.SkipWithError("the scene did not load");
    return;
  }
  mjData* d = mj_makeData(m);
  mjvScene scene;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjr_defaultContext(&con);
  mjv_makeScene(m, &scene, 2000);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  // agrl's "iso" camera: eye (2.05, -1.25, 1.3) looking at (0.55, 0.12, 0.18).
  cam.lookat[0] = 0.55;
  cam.lookat[1] = 0.12;
  cam.lookat[2] = 0.18;
  cam.distance = 2.32;
  cam.azimuth = 137.6;
  cam.elevation = -28.9;
  mjrRect view = {0, 0, w, h};
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  long frame = 0;
  for (auto _ : state) {
    for (int j = 0; j < m->nq; ++j) d->qpos[j] = 0.3 * std::sin(0.05 * frame + j);
    mj_forward(m, d);
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scene);
    mjr_render(view, &scene, &con);
    mjr_readPixels(rgb.data(), nullptr, view, &con);
    benchmark::DoNotOptimize(rgb.data());
    if (frame == 0 && std::getenv("AGRL_MUJOCO_FRAME") != nullptr) {  // a look at what it drew
      std::ofstream ppm(std::getenv("AGRL_MUJOCO_FRAME"), std::ios::binary);
      ppm << "P6\n" << w << " " << h << "\n255\n";
      for (int y = h - 1; y >= 0; --y)  // bottom-up rows
        ppm.write(reinterpret_cast<const char*>(rgb.data()) + static_cast<size_t>(y) * w * 3,
                  w * 3);
    }
    ++frame;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  mjr_freeContext(&con);
  mjv_freeScene(&scene);
  mj_deleteData(d);
  mj_deleteModel(m);
  OSMesaDestroyContext(ctx);
}
BENCHMARK(BM_MujocoRender)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

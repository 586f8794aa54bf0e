#include "sim/demo_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "tests/support/run.h"

namespace agrl::sim {
namespace {

namespace fs = std::filesystem;

DemoFile Sample() {
  DemoFile f;
  f.env = "point";
  f.formula = "F red";
  f.predicates = "{\"red\": \"dist_red < 0.05\"}";
  f.obs_keys = {{"gripper_pos", 3}, {"red_rel", 3}};
  f.feature_names = {"dist_red", "height"};
  for (int k = 0; k < 3; ++k) {
    DemoRecord d;
    int n = 4 + k;
    d.observations = Eigen::MatrixXd::Random(n + 1, 6);
    d.actions = Eigen::MatrixXd::Random(n, 3);
    d.states = Eigen::MatrixXd::Random(
        n + 1, 7);  // a point world with one region: the point, red, the step
    d.features = Eigen::MatrixXd::Random(n + 1, 2);
    d.rewards = Eigen::VectorXd::Random(n);
    d.q = Eigen::VectorXi::LinSpaced(n + 1, 0, 1);
    f.demos.push_back(d);
  }
  return f;
}

class DemoFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Error(const std::string& path) {
    try {
      ReadDemoFile(path);
    } catch (const DemoFileError& e) {
      return e.what();
    }
    return "no error";
  }
  // Rewrites one dataset of demo_1 with a new shape or values.
  void Replace(const std::string& path, const char* dataset, const Eigen::MatrixXd& m) {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    std::string name = std::string("/data/demo_1/") + dataset;
    H5Ldelete(f, name.c_str(), H5P_DEFAULT);
    Eigen::Matrix<double, -1, -1, Eigen::RowMajor> r = m;
    hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
    hid_t s = H5Screate_simple(2, dims, nullptr);
    hid_t d = H5Dcreate2(f, name.c_str(), H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data());
    H5Dclose(d);
    H5Sclose(s);
    H5Fclose(f);
  }
  std::string dir_;
};

TEST_F(DemoFiles, RoundTrip) {
  DemoFile f = Sample();
  std::string path = dir_ + "/d.h5";
  WriteDemoFile(path, f);
  DemoFile g = ReadDemoFile(path);
  EXPECT_EQ(g.env, f.env);
  EXPECT_EQ(g.formula, f.formula);
  EXPECT_EQ(g.predicates, f.predicates);
  EXPECT_EQ(g.feature_names, f.feature_names);
  ASSERT_EQ(g.obs_keys.size(), 2u);
  EXPECT_EQ(g.obs_keys[1].name, "red_rel");
  ASSERT_EQ(g.demos.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(g.demos[k].observations, f.demos[k].observations);
    EXPECT_EQ(g.demos[k].actions, f.demos[k].actions);
    EXPECT_EQ(g.demos[k].states, f.demos[k].states);
    EXPECT_EQ(g.demos[k].features, f.demos[k].features);
    EXPECT_EQ(g.demos[k].rewards, f.demos[k].rewards);
    EXPECT_EQ(g.demos[k].q, f.demos[k].q);
  }
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += 1 + 0 * e.is_regular_file();
  EXPECT_EQ(entries, 1);  // no temporary left
}

TEST_F(DemoFiles, BadFilesNameThePlace) {
  std::string path = dir_ + "/d.h5";
  EXPECT_EQ(Error(dir_ + "/none.h5"), dir_ + "/none.h5: error: no such file");
  {
    std::string text = dir_ + "/t.h5";
    FILE* f = std::fopen(text.c_str(), "w");
    std::fputs("hello", f);
    std::fclose(f);
    EXPECT_EQ(Error(text), text + ": error: not an HDF5 file");
  }
  WriteDemoFile(path, Sample());
  Replace(path, "actions", Eigen::MatrixXd::Zero(5, 2));
  EXPECT_EQ(Error(path),
            path + ": error: /data/demo_1/actions: expected shape (5, 3), found (5, 2)");
  WriteDemoFile(path, Sample());
  Replace(path, "rewards", Eigen::MatrixXd::Zero(4, 1));
  EXPECT_EQ(Error(path),
            path + ": error: /data/demo_1/rewards: expected shape (5, 1), found (4, 1)");
  WriteDemoFile(path, Sample());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(5, 3);
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  Replace(path, "actions", nan);
  EXPECT_EQ(Error(path), path + ": error: /data/demo_1/actions: value at [2][1] is NaN");
  WriteDemoFile(path, Sample());
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/data/demo_1/obs", H5P_DEFAULT);
    H5Fclose(f);
  }
  EXPECT_EQ(Error(path), path + ": error: /data/demo_1/obs: missing group");
  EXPECT_THROW(WriteDemoFile(dir_ + "/no/such/dir/d.h5", Sample()), DemoFileError);
}

}  // namespace
}  // namespace agrl::sim

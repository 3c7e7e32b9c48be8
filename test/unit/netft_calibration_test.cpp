#include <gtest/gtest.h>

#include "fuzzy_walker/io/netft_calibration.h"

using namespace fuzzy_walker::io;

TEST(NetFtCalibration, ParsesTheSensorsXml) {
  NetFtCalibration c;
  std::string why;
  ASSERT_TRUE(parseNetFtCalibration("<?xml version=\"1.0\"?><netftCalibration><calsn>FT1</calsn><calcpf>1000000</calcpf>"
                                    "<calcpt>1000000000</calcpt></netftCalibration>", &c, &why)) << why;
  EXPECT_DOUBLE_EQ(c.counts_per_force, 1e6);
  EXPECT_DOUBLE_EQ(c.counts_per_torque, 1e9);
}

TEST(NetFtCalibration, SaysWhichElementIsMissing) {
  NetFtCalibration c;
  std::string why;
  EXPECT_FALSE(parseNetFtCalibration("<netftCalibration><calcpf>1000000</calcpf></netftCalibration>", &c, &why));
  EXPECT_NE(why.find("calcpt"), std::string::npos) << why;
  EXPECT_FALSE(parseNetFtCalibration("<netftCalibration><calcpf>abc</calcpf><calcpt>1</calcpt></netftCalibration>", &c, &why));
  EXPECT_NE(why.find("calcpf"), std::string::npos) << why;
  EXPECT_FALSE(parseNetFtCalibration("<netftCalibration><calcpf>-5</calcpf><calcpt>1</calcpt></netftCalibration>", &c, &why));
  EXPECT_FALSE(parseNetFtCalibration("<other/>", &c, &why));
  EXPECT_NE(why.find("netftCalibration"), std::string::npos);
  EXPECT_FALSE(parseNetFtCalibration("<netftCalibration><calcpf>", &c, &why));
}

TEST(NetFtCalibration, HttpFailureIsReported) {
  NetFtCalibration c;
  std::string why;
  EXPECT_FALSE(fetchNetFtCalibration("http://127.0.0.1:9/netftcalapi.xml", 0.5, &c, &why));  // discard port: refused
  EXPECT_NE(why.find("failed"), std::string::npos) << why;
}

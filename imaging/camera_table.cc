#include "imaging/camera_table.h"

#include <algorithm>
#include <cctype>

namespace fleetmap::imaging {
namespace {

// Lower case, without spaces, hyphens and underscores: "FC6310S" and
// "fc6310s", "RedEdge-M" and "REDEDGE M" are the same model.
std::string Folded(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c)) out.push_back(static_cast<char>(std::tolower(c)));
  }
  return out;
}

}  // namespace

const std::vector<KnownCamera>& KnownCameras() {
  // Nominal sensor widths from the makers' specifications: 1" = 13.2 mm,
  // 1/2.3" = 6.17 mm, 4/3" = 17.3 mm, APS-C (Sony) = 23.5 mm, full frame
  // = 35.9 mm.
  static const std::vector<KnownCamera> table = {
      {"DJI", "FC330", "DJI Phantom 4", 6.17},
      {"DJI", "FC6310", "DJI Phantom 4 Pro / Advanced", 13.2},
      {"DJI", "FC6310S", "DJI Phantom 4 Pro V2.0", 13.2},
      {"DJI", "FC6310R", "DJI Phantom 4 RTK", 13.2},
      {"DJI", "FC220", "DJI Mavic Pro", 6.17},
      {"DJI", "L1D-20c", "DJI Mavic 2 Pro", 13.2},
      {"DJI", "FC2103", "DJI Mavic Air", 6.17},
      {"DJI", "FC3170", "DJI Mavic Air 2", 6.4},
      {"DJI", "FC3411", "DJI Air 2S", 13.2},
      {"DJI", "L2D-20c", "DJI Mavic 3", 17.3},
      {"DJI", "M3E", "DJI Mavic 3 Enterprise", 17.3},
      {"DJI", "M3M", "DJI Mavic 3 Multispectral (RGB)", 17.3},
      {"DJI", "FC7203", "DJI Mavic Mini", 6.17},
      {"DJI", "FC7303", "DJI Mini 2", 6.17},
      {"DJI", "FC3582", "DJI Mini 3 Pro", 9.7},
      {"DJI", "FC6520", "DJI Zenmuse X5S (Inspire 2)", 17.3},
      {"DJI", "FC6540", "DJI Zenmuse X7 (Inspire 2)", 23.5},
      {"DJI", "ZenmuseP1", "DJI Zenmuse P1 (Matrice 300/350)", 35.9},
      {"Parrot", "Bebop 2", "Parrot Bebop 2", 6.17},
      {"Parrot", "Sequoia", "Parrot Sequoia (RGB)", 6.17},
      {"SONY", "ILCE-6000", "Sony Alpha 6000", 23.5},
      {"SONY", "ILCE-5100", "Sony Alpha 5100", 23.5},
      {"SONY", "ILCE-7RM2", "Sony Alpha 7R II", 35.9},
      {"SONY", "DSC-RX100M3", "Sony RX100 III", 13.2},
      {"SONY", "DSC-RX1RM2", "Sony RX1R II", 35.9},
      {"SONY", "UMC-R10C", "Sony UMC-R10C", 23.2},
      {"Canon", "Canon PowerShot ELPH 300 HS", "Canon PowerShot ELPH 300 HS", 6.17},
      {"Canon", "Canon PowerShot S100", "Canon PowerShot S100", 7.44},
      {"Canon", "Canon PowerShot S110", "Canon PowerShot S110", 7.44},
      {"Canon", "Canon PowerShot SX260 HS", "Canon PowerShot SX260 HS", 6.17},
      {"GoPro", "HERO4 Black", "GoPro HERO4 Black", 6.17},
      {"GoPro", "HERO5 Black", "GoPro HERO5 Black", 6.17},
      {"GoPro", "HERO7 Black", "GoPro HERO7 Black", 6.17},
      {"MicaSense", "RedEdge-M", "MicaSense RedEdge-M", 4.8},
      {"MicaSense", "RedEdge-MX", "MicaSense RedEdge-MX", 4.8},
  };
  return table;
}

double KnownSensorWidthMm(const std::string& make, const std::string& model) {
  const std::string m = Folded(make), d = Folded(model);
  if (d.empty()) return 0.0;
  for (const KnownCamera& c : KnownCameras()) {
    const std::string cm = Folded(c.make);
    if (m.compare(0, cm.size(), cm) == 0 && d == Folded(c.model)) return c.sensor_width_mm;
  }
  return 0.0;
}

}  // namespace fleetmap::imaging

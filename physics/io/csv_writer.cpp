#include "physics/io/csv_writer.hpp"

#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"

namespace telenano::io {

void write_csv(const core::HeightMap& map, const std::string& path) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  const std::string z_col = map.z_unit.empty() ? "z" : "z_" + map.z_unit;
  out << "col,row,x_m,y_m," << z_col << "\n";
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c)
      out << c << ',' << r << ',' << json::format_number(map.x_of_col(c)) << ','
          << json::format_number(map.y_of_row(r)) << ',' << json::format_number(map.at(c, r)) << '\n';
  file.commit();
}

}  // namespace telenano::io

#include "model/tiling.hpp"

#include <cmath>
#include <string>

#include "model/errors.hpp"

namespace granpack {
namespace {

// Index of copy (c_x, c_y, c_z) of grain `grain` among n grains per copy.
int copy_index(int grain, int n, int k, const int c[3]) {
  return grain + n * (c[0] + k * (c[1] + k * c[2]));
}

// The image shift s of contact (i, j): x_j + s∘L is the image of j that touches i.
void image_shift(const Packing& p, int i, int j, int s[3]) {
  const Vec3 r = p.cell.minimum_image(p.position[j] - p.position[i]);
  for (int a = 0; a < 3; ++a)
    s[a] = static_cast<int>(
        std::lround((p.position[i][a] + r[a] - p.position[j][a]) / p.cell.length[a]));
}

void tile_contacts(const Packing& p, int k, Packing* out) {
  const int n = p.size();
  const ContactStore& in = p.contacts;
  for (std::size_t q = 0; q < in.size(); ++q) {
    int s[3];
    image_shift(p, in.i[q], in.j[q], s);
    for (int cz = 0; cz < k; ++cz)
      for (int cy = 0; cy < k; ++cy)
        for (int cx = 0; cx < k; ++cx) {
          const int ci[3] = {cx, cy, cz};
          int cj[3];
          for (int a = 0; a < 3; ++a) cj[a] = ((ci[a] + s[a]) % k + k) % k;
          const int a = copy_index(in.i[q], n, k, ci), b = copy_index(in.j[q], n, k, cj);
          if (a < b)
            out->contacts.push_back(a, b, in.tangential_force[q], in.normal[q], in.overlap[q]);
          else
            out->contacts.push_back(b, a, -in.tangential_force[q], -in.normal[q], in.overlap[q]);
        }
  }
}

}  // namespace

Packing tile_packing(const Packing& p, int k) {
  if (k < 1 || k > 64)
    throw InputError("tile: K = " + std::to_string(k) + " copies per axis: must be 1 to 64");
  p.validate();
  const int n = p.size();
  if (static_cast<long long>(n) * k * k * k > 2000000000LL)
    throw InputError("tile: " + std::to_string(n) + " grains x " + std::to_string(k) +
                     "^3 copies exceed 2e9 grains");
  Packing out;
  out.material = p.material;
  out.pressure = p.pressure;
  out.cell = p.cell;
  out.cell.length = p.cell.length * k;
  out.cell.length_fine.setZero();
  out.resize(n * k * k * k);
  for (int cz = 0; cz < k; ++cz)
    for (int cy = 0; cy < k; ++cy)
      for (int cx = 0; cx < k; ++cx) {
        const int c[3] = {cx, cy, cz};
        const Vec3 shift(cx * p.cell.length[0], cy * p.cell.length[1], cz * p.cell.length[2]);
        for (int g = 0; g < n; ++g) {
          const int t = copy_index(g, n, k, c);
          out.position[t] = out.cell.wrap(p.position[g] + shift);
          out.velocity[t] = p.velocity[g];
          out.angular_velocity[t] = p.angular_velocity[g];
          out.radius[t] = p.radius[g];
        }
      }
  tile_contacts(p, k, &out);
  return out;
}

}  // namespace granpack

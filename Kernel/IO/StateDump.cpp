#include "IO/StateDump.h"

#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace janssen {

void writeParticleStateCsv(const std::string& path, const ParticleHandler& particles, double time,
                           std::uint64_t step, const std::string& reason) {
    std::ofstream out(path);
    if (!out) {
        throw std::runtime_error("cannot write state dump '" + path + "'");
    }
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    out << "# time " << time << " s, step " << step << "\n# reason: " << reason << "\n";
    out << "index,id,species,radius,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz\n";
    for (std::size_t i = 0; i < particles.size(); ++i) {
        out << i << ',' << particles.id[i] << ',' << particles.species[i] << ',' << particles.radius[i];
        for (const auto* array :
             {&particles.position, &particles.velocity, &particles.angularVelocity, &particles.force}) {
            const Vec3& v = (*array)[i];
            out << ',' << v[0] << ',' << v[1] << ',' << v[2];
        }
        out << '\n';
    }
    if (!out) {
        throw std::runtime_error("writing state dump '" + path + "' failed");
    }
}

} // namespace janssen

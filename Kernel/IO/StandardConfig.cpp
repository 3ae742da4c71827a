#include "IO/StandardConfig.h"

#include "DPMBase.h"
#include "IO/InputError.h"

namespace janssen {

void declareStandardKeys(ConfigSchema& schema) {
    schema.addDouble("time.max", 1.0, "s", "simulated time at which the run ends", Range::nonNegative());
    schema.addDouble("time.step", 0.0, "s", "time step; 0 = step_fraction x the smallest contact time",
                     Range::nonNegative());
    schema.addDouble("time.step_fraction", 0.02, "", "time step as a fraction of the smallest contact time",
                     Range::leftOpen(0.0, 0.2));
    schema.addBool("time.quiet_stretches", true,
                   "take the steps in which no hook or output has work (between two CSV samples) as one "
                   "quiet stretch: the same trajectory and output bit for bit, faster "
                   "(Documentation/Performance.md); false = one step at a time");

    schema.addString("output.name", "simulation", "base name of every output file");
    schema.addDouble("output.csv_interval", 0.01, "s",
                     "averaging interval of the CSV time series; 0 = no CSV", Range::nonNegative());
    schema.addDouble("output.vtk_interval", 0.0, "s", "time between VTK frames; 0 = no VTK output",
                     Range::nonNegative());
    schema.addBool("output.vtk_compress", true, "zlib-compress the VTK files' binary data");
    schema.addInteger("output.restart_interval", 0, "steps",
                      "steps between restart files; 0 = only at the end (and on SIGINT/SIGTERM)",
                      Range::nonNegative());
    schema.addBool("output.progress", true, "show a progress line on stderr");

    schema.addInteger("random.seed", 5489, "", "seed of the random generator (insertion and the like)",
                      Range::nonNegative());
    schema.addInteger("parallel.threads", 1, "",
                      "threads of the force loops; results are the same bit for bit for any count",
                      Range::closed(1, 256));
    schema.addInteger("parallel.sort_interval", 1000, "steps",
                      "renumber the particles by linked cell every this many steps (0 = never; LAMMPS's "
                      "default is also 1000), for memory locality: 5-10 % faster on one thread, needed for "
                      "more than one to pay (Documentation/PerformanceLog.md); particles keep their ids; "
                      "changes the trajectory's bits (the order of force sums), not the physics",
                      Range::nonNegative());
    schema.addDouble(
        "neighbours.skin", 0.1, "",
        "Verlet skin as a fraction of the largest particle diameter: the lists hold pairs "
        "closer than r_i + r_j + skin and are rebuilt once a particle has moved half of it; "
        "thinner = shorter lists, more rebuilds; 0.05-0.1 were the fastest, 0.02 and 0.2 up to 7 % slower "
        "(Documentation/PerformanceLog.md, \"The Verlet skin\"); the trajectory is the same bit "
        "for bit for any skin",
        Range::leftOpen(0.0, 1.0));
}

void applyStandardKeys(const Config& config, DPMBase& simulation) {
    const auto name = config.get<std::string>("output.name");
    if (name.empty() || name.find_first_of("/\\") != std::string::npos || name == "." || name == "..") {
        throw InputError("config key 'output.name' = '" + name +
                         "' is not a file name (empty, or has a '/')");
    }
    simulation.setName(name);
    simulation.setTimeMax(config.get<double>("time.max"));
    const double step = config.get<double>("time.step");
    if (step > 0.0) {
        simulation.setTimeStep(step);
    } else {
        simulation.setTimeStepFraction(config.get<double>("time.step_fraction"));
    }
    simulation.setQuietStretches(config.get<bool>("time.quiet_stretches"));
    simulation.random() = RandomGenerator(config.get<std::uint64_t>("random.seed"));
    simulation.interactions().setThreadCount(config.get<unsigned>("parallel.threads"));
    simulation.setSortInterval(config.get<std::uint64_t>("parallel.sort_interval"));
    simulation.interactions().setSkinFraction(config.get<double>("neighbours.skin"));
}

OutputSettings OutputSettings::fromConfig(const Config& config) {
    OutputSettings settings;
    settings.csvInterval = config.get<double>("output.csv_interval");
    settings.vtkInterval = config.get<double>("output.vtk_interval");
    settings.vtkCompress = config.get<bool>("output.vtk_compress");
    settings.restartInterval = config.get<std::uint64_t>("output.restart_interval");
    settings.progress = config.get<bool>("output.progress");
    return settings;
}

} // namespace janssen

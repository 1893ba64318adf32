# sph/: the weakly-compressible SPH fluid solver (issue "SPH fluid solver"); nothing built yet.

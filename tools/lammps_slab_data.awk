# lammps_slab_data.awk -- the data file of tools/lammps_slab.in: the 500 x 20 square lattice
# of params/bench/slab_500x20.ini (pitch 2 cm, one fixed row below), bonded to the
# 4 lattice neighbours (19 480 bonds).  awk -f tools/lammps_slab_data.awk > FILE
BEGIN {
    nx = 500; ny = 20; p = 0.02; nm = nx * ny
    nb = (nx - 1) * ny + nx * (ny - 1)
    print "LAMMPS data: slab_500x20 lattice (tools/bench.sh)\n"
    printf "%d atoms\n%d bonds\n2 atom types\n1 bond types\n\n", nm + nx, nb
    printf "-0.05 %.4f xlo xhi\n-0.05 0.6 ylo yhi\n-0.01 0.01 zlo zhi\n\nAtoms # hybrid\n\n", nx * p + 0.05
    for (iy = 0; iy < ny; iy++) for (ix = 0; ix < nx; ix++)
        printf "%d 1 %.6f %.6f 0 1 %.3f 1000\n", 1 + iy * nx + ix, ix * p, p + iy * p, p
    for (ix = 0; ix < nx; ix++) printf "%d 2 %.6f 0 0 0 %.3f 1000\n", nm + 1 + ix, ix * p, p
    print "\nBonds\n"
    b = 0
    for (iy = 0; iy < ny; iy++) for (ix = 0; ix < nx; ix++) {
        a = 1 + iy * nx + ix
        if (ix + 1 < nx) printf "%d 1 %d %d\n", ++b, a, a + 1
        if (iy + 1 < ny) printf "%d 1 %d %d\n", ++b, a, a + nx
    }
}

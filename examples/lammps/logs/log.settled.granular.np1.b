LAMMPS (22 Jul 2025 - Update 4)
OMP_NUM_THREADS environment is not set. Defaulting to 1 thread.
  using 1 OpenMP thread(s) per MPI task
# Deposition of adhesive silica particles on a wall, then agglomeration, with adhfit's exact
# law (pair adhfit + fix adhfit/wall) — or, with -var law granular, LAMMPS's nearest built-in
# model (dmt + mindlin/force) in the same scene, for the cost per pair and step.
#   LD_LIBRARY_PATH=VENV/lib VENV/bin/mpirun -np 1 VENV/bin/lmp -in in.deposit -var plugin PATH
#   LD_LIBRARY_PATH=VENV/lib VENV/bin/mpirun -np 2 VENV/bin/lmp -in in.deposit -var plugin PATH
#
# The scene starts dense: 3072 spheres of R = 0.6 µm (the reference silica of docs/model.md
# §8, AD1) on an fcc lattice whose nearest surfaces are `gap` apart, the bottom layer `gap`
# above the wall z = 0, all moving down at `vdown` with a random velocity, uniform in
# [-vrand, vrand] in each component, on top. After about 0.1 µs the particles touch each
# other and the wall, well below the critical velocities (sqrt(2W/m_eff): 0.709 m/s on the
# wall, 1.002 m/s between two spheres), so every contact sticks (c_ad[1] = c_ad[2]) and the
# column settles onto the wall as one agglomerate. The random components are a hash of each atom's starting
# position, and the atoms are numbered by position, so the scene is the same on any number of
# ranks.
#
# Time step (adhfit export lammps): dt <= min(t_c/50, a_F0/(5 v_max)), v_max the largest
# impact velocity. Two spheres meet at most at 2 max|v| (max|v| is the thermo column c_vmax:
# at most 0.4714 m/s here), 0.943 m/s; dt = 6e-11 s is a_F0/(5 v) for
# v = 1.12 m/s, and t_c/50 (Hertz, R_eff = R/2, m_eff = m/2) is >= 6e-11 s up to 1.77 m/s
# (the wall, R_eff = R, m_eff = m, allows more).
#
# Options (-var NAME VALUE): law adhfit|granular; plugin PATH; steps; thermo; dt; cells and
# layers (4*cells^2*layers atoms); gap, vdown, vrand; dump 1 (positions every `dumpevery`
# steps into `dumpfile`); sort N (LAMMPS's spatial sort of the atoms every N steps, 0: off;
# it changes the order of the force sums, not the physics); write 1 / read 1 (write the end
# state into, or start from, the data file `data`, e.g. the settled agglomerate; a data file
# has no contact histories, so the contacts start fresh).
variable law index adhfit
variable plugin index ../../plugins/lammps/build/adhfit_lammps.so
variable cells index 16
variable layers index 3
variable gap index 50e-9
variable vdown index 0.2
variable vrand index 0.2
variable dt index 6e-11
variable steps index 50000
variable thermo index 1000
variable dump index 0
variable dumpevery index 5000
variable dumpfile index dump.txt
variable sort index 1000
variable write index 0
variable read index 0
variable data index deposit.data
units si
atom_style sphere
atom_modify map array
boundary p p f
newton off
comm_modify vel yes
variable R equal 0.6e-6
variable a equal sqrt(2)*(2*v_R+v_gap)
variable L equal v_cells*v_a
variable z0 equal v_R+v_gap
if "${read} == 1" then   "read_data ${data}" else   "region box block 0 ${L} 0 ${L} 0 20e-6"   "create_box 1 box"   "lattice fcc ${a} origin 0.25 0.25 $(v_z0/v_a)"   "region column block 0 ${L} 0 ${L} $(v_z0-0.1*v_a) $(v_z0+(v_layers-0.5+0.1)*v_a) units box"   "create_atoms 1 region column"   "set type 1 diameter $(2*v_R)"   "set type 1 density 2201"   "variable hx atom 43758.5453*sin(1e6*(12.9898*x+78.233*y+37.719*z))"   "variable hy atom 24634.6345*sin(1e6*(39.3468*x+11.135*y+83.155*z))"   "variable hz atom 56445.2139*sin(1e6*(73.156*x+52.235*y+9.151*z))"   "variable vx atom v_vrand*(2*(v_hx-floor(v_hx))-1)"   "variable vy atom v_vrand*(2*(v_hy-floor(v_hy))-1)"   "variable vz atom v_vrand*(2*(v_hz-floor(v_hz))-1)-v_vdown"   "velocity all set v_vx v_vy v_vz"
read_data ${data}
read_data deposit.data
Reading data file ...
  orthogonal box = (0 0 0) to (2.8284271e-05 2.8284271e-05 2e-05)
  1 by 1 by 1 MPI processor grid
  reading atoms ...
  3072 atoms
  reading velocities ...
  3072 velocities
  read_data CPU = 0.056 seconds
atom_modify sort ${sort} 0.0
atom_modify sort 1000 0.0
variable speed atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax all reduce max v_speed
# Pairs in geometric contact (centres closer than R_i + R_j), counted the same for both laws.
compute nc all contact/atom
compute ncs all reduce sum c_nc
variable pairs equal c_ncs/2
# granular: the mapping of adhfit export lammps, gamma = F_L/(4 pi R_eff) with R_eff = R/2
# between two spheres and R against the wall (F_L = 5 nN at first touch on both).
if "${law} == adhfit" then   "plugin load ${plugin}"   "pair_style adhfit"   "pair_coeff * * 38.616e9 5.838e9 0.3 0.336e-9 5e-9 0.5e-15 AD1"   "fix wall all adhfit/wall zlo 0.0 38.616e9 5.838e9 0.3 0.336e-9 5e-9 0.5e-15 AD1"   "compute ad all adhfit"   "thermo_style custom step atoms c_ad[1] c_ad[2] c_ad[3] c_ad[4] ke c_vmax v_pairs" else   "pair_style granular"   "pair_coeff * * dmt 77.232e9 0.0 0.0 1.3262911924324613e-3 damping viscoelastic tangential mindlin/force 46.704e9 0.0 0.3"   "fix wall all wall/gran granular dmt 77.232e9 0.0 0.0 6.631455962162307e-4 damping viscoelastic tangential mindlin/force 46.704e9 0.0 0.3 zplane 0.0 NULL"   "thermo_style custom step atoms ke c_vmax v_pairs"
pair_style granular
pair_coeff * * dmt 77.232e9 0.0 0.0 1.3262911924324613e-3 damping viscoelastic tangential mindlin/force 46.704e9 0.0 0.3
fix wall all wall/gran granular dmt 77.232e9 0.0 0.0 6.631455962162307e-4 damping viscoelastic tangential mindlin/force 46.704e9 0.0 0.3 zplane 0.0 NULL
thermo_style custom step atoms ke c_vmax v_pairs
neighbor 1e-7 bin
neigh_modify delay 0 every 1 check yes
# create_atoms numbers the atoms rank by rank; this numbers them by position, as on one rank.
if "${read} == 0" then "reset_atoms id sort yes"
fix 1 all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
timestep ${dt}
timestep 6e-11
thermo_modify format float %.17g
thermo ${thermo}
thermo 1000
if "${dump} == 1" then   "dump d all custom ${dumpevery} ${dumpfile} id x y z"   "dump_modify d sort id format float %.17g"
# The neighbour pairs at the start (of the lattice: no pair within a_F0 yet, nothing evaluated).
if "${read} == 0" then "run 0"
run ${steps}
run 10000
Generated 0 of 0 mixed pair_coeff terms from geometric mixing rule
Neighbor list info ...
  update: every = 1 steps, delay = 0 steps, check = yes
  max neighbors/atom: 2000, page size: 100000
  master list distance cutoff = 1.3e-06
  ghost atom cutoff = 1.3e-06
  binsize = 6.5e-07, bins = 44 44 31
  2 neighbor lists, perpetual/occasional/extra = 1 1 0
  (1) pair granular, perpetual
      attributes: half, newton off, size, history
      pair build: half/size/bin/atomonly/newtoff
      stencil: full/bin/3d
      bin: standard
  (2) compute contact/atom, occasional
      attributes: half, newton off, size
      pair build: half/size/bin/atomonly/newtoff
      stencil: full/bin/3d
      bin: standard
Per MPI rank memory allocation (min/avg/max) = 11.42 | 11.42 | 11.42 Mbytes
   Step        Atoms        KinEng         c_vmax        v_pairs    
         0        3072  2.1436361414302853e-16 0.053095644572552995 5857
      1000        3072  6.3655476132931378e-14 0.30445592014597522 84
      2000        3072  6.1731264941716481e-14 0.30445579107872195 81
      3000        3072  5.9978569788516772e-14 0.30445566201255181 62
      4000        3072  5.8227244754529236e-14 0.29647292247038753 65
      5000        3072  5.6446760509048413e-14 0.29647237997760406 60
      6000        3072  5.4334205463010998e-14 0.28923936527794519 54
      7000        3072  5.2548128958464722e-14 0.28923894615745749 56
      8000        3072  5.1005093371506888e-14 0.2968940408999019 44
      9000        3072  4.9548564858851012e-14 0.2968935376567583 41
     10000        3072  4.8034339229964401e-14 0.29689303441392861 45
Loop time of 3.86877 on 1 procs for 10000 steps with 3072 atoms

91.2% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 2.7895     | 2.7895     | 2.7895     |   0.0 | 72.10
Neigh   | 0.0029266  | 0.0029266  | 0.0029266  |   0.0 |  0.08
Comm    | 0.063925   | 0.063925   | 0.063925   |   0.0 |  1.65
Output  | 0.0058355  | 0.0058355  | 0.0058355  |   0.0 |  0.15
Modify  | 0.92116    | 0.92116    | 0.92116    |   0.0 | 23.81
Other   |            | 0.08545    |            |       |  2.21

Nlocal:           3072 ave        3072 max        3072 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Nghost:            455 ave         455 max         455 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Neighs:          16164 ave       16164 max       16164 min
Histogram: 1 0 0 0 0 0 0 0 0 0

Total # of neighbors = 16164
Ave neighs/atom = 5.2617188
Neighbor list builds = 3
Dangerous builds = 0
if "${write} == 1" then "write_data ${data} nocoeff"
Total wall time: 0:00:03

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
region box block 0 ${L} 0 ${L} 0 20e-6
region box block 0 2.82842712474619e-05 0 ${L} 0 20e-6
region box block 0 2.82842712474619e-05 0 2.82842712474619e-05 0 20e-6
create_box 1 box
Created orthogonal box = (0 0 0) to (2.8284271e-05 2.8284271e-05 2e-05)
  2 by 1 by 1 MPI processor grid
lattice fcc ${a} origin 0.25 0.25 $(v_z0/v_a)
lattice fcc 1.76776695296637e-06 origin 0.25 0.25 $(v_z0/v_a)
lattice fcc 1.76776695296637e-06 origin 0.25 0.25 0.36769552621700446471
Lattice spacing in x,y,z = 1.767767e-06 1.767767e-06 1.767767e-06
region column block 0 ${L} 0 ${L} $(v_z0-0.1*v_a) $(v_z0+(v_layers-0.5+0.1)*v_a) units box
region column block 0 2.82842712474619e-05 0 ${L} $(v_z0-0.1*v_a) $(v_z0+(v_layers-0.5+0.1)*v_a) units box
region column block 0 2.82842712474619e-05 0 2.82842712474619e-05 $(v_z0-0.1*v_a) $(v_z0+(v_layers-0.5+0.1)*v_a) units box
region column block 0 2.82842712474619e-05 0 2.82842712474619e-05 4.7322330470336304959e-07 $(v_z0+(v_layers-0.5+0.1)*v_a) units box
region column block 0 2.82842712474619e-05 0 2.82842712474619e-05 4.7322330470336304959e-07 5.2461940777125616635e-06 units box
create_atoms 1 region column
Created 3072 atoms
  using lattice units in orthogonal box = (0 0 0) to (2.8284271e-05 2.8284271e-05 2e-05)
  create_atoms CPU = 0.002 seconds
set type 1 diameter $(2*v_R)
set type 1 diameter 1.1999999999999999457e-06
Setting atom values ...
  3072 settings made for diameter
set type 1 density 2201
Setting atom values ...
  3072 settings made for density
variable hx atom 43758.5453*sin(1e6*(12.9898*x+78.233*y+37.719*z))
variable hy atom 24634.6345*sin(1e6*(39.3468*x+11.135*y+83.155*z))
variable hz atom 56445.2139*sin(1e6*(73.156*x+52.235*y+9.151*z))
variable vx atom v_vrand*(2*(v_hx-floor(v_hx))-1)
variable vy atom v_vrand*(2*(v_hy-floor(v_hy))-1)
variable vz atom v_vrand*(2*(v_hz-floor(v_hz))-1)-v_vdown
velocity all set v_vx v_vy v_vz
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
plugin load ${plugin}
plugin load /work/wt-ex/plugins/lammps/build/adhfit_lammps.so
Loading plugin: adhfit's adhesive-dissipative contact law (Jasevicius et al. 2014) by adhfit
Loading plugin: adhfit's contact law between spheres and a plane by adhfit
Loading plugin: per-contact history of pair adhfit (created by the pair style) by adhfit
Loading plugin: stuck contacts and the energy lost to W and friction by adhfit
pair_style adhfit
pair_coeff * * 38.616e9 5.838e9 0.3 0.336e-9 5e-9 0.5e-15 AD1
fix wall all adhfit/wall zlo 0.0 38.616e9 5.838e9 0.3 0.336e-9 5e-9 0.5e-15 AD1
compute ad all adhfit
thermo_style custom step atoms c_ad[1] c_ad[2] c_ad[3] c_ad[4] ke c_vmax v_pairs
neighbor 1e-7 bin
neigh_modify delay 0 every 1 check yes
# create_atoms numbers the atoms rank by rank; this numbers them by position, as on one rank.
if "${read} == 0" then "reset_atoms id sort yes"
reset_atoms id sort yes
Resetting atom IDs ...
Generated 0 of 0 mixed pair_coeff terms from geometric mixing rule
Neighbor list info ...
  update: every = 1 steps, delay = 0 steps, check = yes
  max neighbors/atom: 2000, page size: 100000
  master list distance cutoff = 1.300336e-06
  ghost atom cutoff = 1.300336e-06
  binsize = 6.50168e-07, bins = 44 44 31
  2 neighbor lists, perpetual/occasional/extra = 1 1 0
  (1) pair adhfit, perpetual
      attributes: half, newton off
      pair build: half/bin/atomonly/newtoff
      stencil: full/bin/3d
      bin: standard
  (2) compute contact/atom, occasional
      attributes: half, newton off, size
      pair build: half/size/bin/atomonly/newtoff
      stencil: full/bin/3d
      bin: standard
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
run 0
Generated 0 of 0 mixed pair_coeff terms from geometric mixing rule
Per MPI rank memory allocation (min/avg/max) = 48.17 | 48.17 | 48.17 Mbytes
   Step        Atoms       c_ad[1]        c_ad[2]        c_ad[3]        c_ad[4]         KinEng         c_vmax        v_pairs    
         0        3072  0 0 0 0 2.4299313254297129e-13 0.47139356723697928 0
Loop time of 0.00143795 on 2 procs for 0 steps with 3072 atoms

96.9% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0          | 0          | 0          |   0.0 |  0.00
Neigh   | 0          | 0          | 0          |   0.0 |  0.00
Comm    | 0          | 0          | 0          |   0.0 |  0.00
Output  | 0          | 0          | 0          |   0.0 |  0.00
Modify  | 0          | 0          | 0          |   0.0 |  0.00
Other   |            | 0.001438   |            |       |100.00

Nlocal:           1536 ave        1536 max        1536 min
Histogram: 2 0 0 0 0 0 0 0 0 0
Nghost:            300 ave         300 max         300 min
Histogram: 2 0 0 0 0 0 0 0 0 0
Neighs:           8714 ave        8714 max        8714 min
Histogram: 2 0 0 0 0 0 0 0 0 0

Total # of neighbors = 17428
Ave neighs/atom = 5.6731771
Neighbor list builds = 0
Dangerous builds = 0
run ${steps}
run 50000
Generated 0 of 0 mixed pair_coeff terms from geometric mixing rule
Per MPI rank memory allocation (min/avg/max) = 48.42 | 48.42 | 48.42 Mbytes
   Step        Atoms       c_ad[1]        c_ad[2]        c_ad[3]        c_ad[4]         KinEng         c_vmax        v_pairs    
         0        3072  0 0 0 0 2.4299313254297129e-13 0.47139356723697928 0
      1000        3072  0 0 0 0 2.4299384818374913e-13 0.47139405945297097 0
      2000        3072  40 40 8.5727079160036831e-16 9.1339324470769594e-17 2.3950856447021561e-13 0.47139455166918359 40
      3000        3072  774 774 1.3732546448383732e-14 6.1477830348608253e-15 1.9132011419589232e-13 0.46605688730123801 624
      4000        3072  1604 1604 1.7665656785336645e-14 1.6048598621503217e-14 1.5689254451135433e-13 0.46497617759013149 1343
      5000        3072  2334 2334 1.9979088520549527e-14 2.7724103920899841e-14 1.2993699370131674e-13 0.42912878917920666 2015
      6000        3072  2942 2942 2.0366273877947647e-14 3.8663506086073455e-14 1.0873152770840817e-13 0.41602573589849234 2581
      7000        3072  3436 3436 2.1293211472766943e-14 4.8859406509910664e-14 9.0202777240183137e-14 0.41602628656496726 3037
      8000        3072  3895 3895 2.1228323705550782e-14 5.8937876383221765e-14 7.4281508361192404e-14 0.35342463322362427 3469
      9000        3072  4249 4249 2.22919705512996e-14 6.7960410453210533e-14 6.0366482332526974e-14 0.35300511798191364 3801
     10000        3072  4550 4550 2.2254108460453764e-14 7.6115220418637284e-14 4.9885623802577368e-14 0.31344432018554985 4092
     11000        3072  4813 4813 2.2675576155599326e-14 8.4598145103386381e-14 3.9097529920836201e-14 0.28642986490218053 4348
     12000        3072  5039 5039 2.2765156112357012e-14 9.1771787518623927e-14 3.0528707554660064e-14 0.28519906403605294 4569
     13000        3072  5209 5209 2.2876246557948103e-14 9.8098808323765447e-14 2.3838396282242278e-14 0.2767381139696537 4738
     14000        3072  5364 5364 2.2917131349175349e-14 1.0329082947038007e-13 1.8360589554812827e-14 0.26111327555969904 4891
     15000        3072  5513 5513 2.3019847528149484e-14 1.0796992571436726e-13 1.3473589792026874e-14 0.25897880277523044 5040
     16000        3072  5624 5624 2.3064887930566806e-14 1.1173591442767247e-13 9.9985051152180476e-15 0.27031794314521396 5149
     17000        3072  5730 5730 2.3140926645500087e-14 1.1520656610632325e-13 6.8024484365747409e-15 0.20290019331619216 5254
     18000        3072  5811 5811 2.313234323928507e-14 1.1735654627722748e-13 5.1437153656880831e-15 0.17906254627512991 5335
     19000        3072  5882 5882 2.3298095374910444e-14 1.1901493624793334e-13 3.7539107801082713e-15 0.17002628999425698 5405
     20000        3072  5939 5939 2.3139655073408387e-14 1.2019417813018008e-13 2.8486913430070217e-15 0.17299901623903302 5461
     21000        3072  5978 5978 2.3173859626714544e-14 1.2088837436023903e-13 2.3498331455817198e-15 0.17986807082987316 5499
     22000        3072  6010 6010 2.3240469320689264e-14 1.214080876732053e-13 1.9895358907905533e-15 0.1758469977809772 5530
     23000        3072  6045 6045 2.3166286929210071e-14 1.2184717271275252e-13 1.656662626501701e-15 0.15518735924593355 5564
     24000        3072  6077 6077 2.3129189025522076e-14 1.221948651964343e-13 1.3404041284831361e-15 0.12577743766428678 5595
     25000        3072  6102 6102 2.3147135990384381e-14 1.2243106812862207e-13 1.2031558742348431e-15 0.13185053200035007 5620
     26000        3072  6119 6119 2.3241256893012486e-14 1.2260584201418917e-13 1.0346576234245004e-15 0.12789506635622758 5637
     27000        3072  6144 6144 2.3184674018271413e-14 1.227809741616409e-13 9.2947644803762578e-16 0.1260847937886756 5662
     28000        3072  6161 6161 2.3222901528096915e-14 1.2290941961383868e-13 8.5636717267630318e-16 0.13583832765448531 5679
     29000        3072  6180 6180 2.3228778774285502e-14 1.2307303068308086e-13 7.2592273151531598e-16 0.099362927583806507 5698
     30000        3072  6193 6193 2.3183193755234332e-14 1.2317098655653491e-13 6.6561877699145853e-16 0.096506555301543853 5711
     31000        3072  6207 6207 2.3190958319462639e-14 1.2325360769640509e-13 5.9330907195500888e-16 0.098465440025043552 5724
     32000        3072  6219 6219 2.3198105504128524e-14 1.233228513126285e-13 5.5425606706386186e-16 0.096822111803999356 5736
     33000        3072  6226 6226 2.3185601617079744e-14 1.2340364143453496e-13 4.9761457967088829e-16 0.089920887595549726 5743
     34000        3072  6237 6237 2.3123692210131667e-14 1.2344999044804258e-13 4.4775950437242742e-16 0.089465521434839726 5753
     35000        3072  6246 6246 2.3212437490128948e-14 1.2348538648201751e-13 4.3508392576587192e-16 0.092779221500339681 5761
     36000        3072  6258 6258 2.3156671337995008e-14 1.2353261165118516e-13 4.0858857475720139e-16 0.075737633694596171 5773
     37000        3072  6259 6259 2.317530084794351e-14 1.2356267925559011e-13 3.8429615207773455e-16 0.07714299028221458 5774
     38000        3072  6267 6267 2.3243092968872864e-14 1.2358093083142596e-13 3.7322567700115527e-16 0.073565328243343317 5782
     39000        3072  6278 6278 2.3153804929726552e-14 1.2363019840161409e-13 3.3562476624488147e-16 0.070757378547545546 5793
     40000        3072  6284 6284 2.3176950263669108e-14 1.2364561511832323e-13 3.417619592180259e-16 0.072234865467186216 5799
     41000        3072  6292 6292 2.3191739644556611e-14 1.2367436226269245e-13 3.156613902516011e-16 0.065423655386782881 5807
     42000        3072  6297 6297 2.3121324638124908e-14 1.2369110987681218e-13 3.0193775329911574e-16 0.063357472466652007 5812
     43000        3072  6307 6307 2.3150172011913556e-14 1.2372400436924023e-13 2.8180292070928686e-16 0.062422323913614658 5822
     44000        3072  6313 6313 2.3214018061005995e-14 1.2374929125796725e-13 2.7242846099267175e-16 0.064855558672830507 5828
     45000        3072  6319 6319 2.3201115545522531e-14 1.2376405933504907e-13 2.6497526744349397e-16 0.063266198411829178 5834
     46000        3072  6323 6323 2.3223802556123542e-14 1.2378139198912983e-13 2.5545694983434594e-16 0.061694027492725297 5838
     47000        3072  6326 6326 2.311491808150485e-14 1.2379034284486919e-13 2.4570809841824381e-16 0.058528977345798462 5841
     48000        3072  6330 6330 2.3168716555963608e-14 1.2380914084515804e-13 2.4409077784391816e-16 0.069438808877123462 5845
     49000        3072  6339 6339 2.320699134208882e-14 1.2383004094631298e-13 2.2706381230387512e-16 0.055236260776496592 5854
     50000        3072  6342 6342 2.3176712389528065e-14 1.2384268334498946e-13 2.1436155805126309e-16 0.053091703673926113 5857
Loop time of 91.4803 on 2 procs for 50000 steps with 3072 atoms

58.1% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 41.89      | 43.741     | 45.592     |  28.0 | 47.81
Neigh   | 0.0076269  | 0.0077742  | 0.0079215  |   0.2 |  0.01
Comm    | 32.042     | 33.29      | 34.538     |  21.6 | 36.39
Output  | 0.081694   | 0.092743   | 0.10379    |   3.6 |  0.10
Modify  | 4.233      | 4.3839     | 4.5348     |   7.2 |  4.79
Other   |            | 9.965      |            |       | 10.89

Nlocal:           1536 ave        1536 max        1536 min
Histogram: 2 0 0 0 0 0 0 0 0 0
Nghost:          391.5 ave         393 max         390 min
Histogram: 1 0 0 0 0 0 0 0 0 1
Neighs:         7519.5 ave        7524 max        7515 min
Histogram: 1 0 0 0 0 0 0 0 0 1

Total # of neighbors = 15039
Ave neighs/atom = 4.8955078
Neighbor list builds = 10
Dangerous builds = 0
if "${write} == 1" then "write_data ${data} nocoeff"
Total wall time: 0:01:31

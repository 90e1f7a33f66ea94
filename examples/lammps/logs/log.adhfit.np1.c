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
  1 by 1 by 1 MPI processor grid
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
  create_atoms CPU = 0.006 seconds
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
Per MPI rank memory allocation (min/avg/max) = 48.33 | 48.33 | 48.33 Mbytes
   Step        Atoms       c_ad[1]        c_ad[2]        c_ad[3]        c_ad[4]         KinEng         c_vmax        v_pairs    
         0        3072  0 0 0 0 2.4299313254297109e-13 0.47139356723697928 0
Loop time of 2.945e-06 on 1 procs for 0 steps with 3072 atoms

34.0% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0          | 0          | 0          |   0.0 |  0.00
Neigh   | 0          | 0          | 0          |   0.0 |  0.00
Comm    | 0          | 0          | 0          |   0.0 |  0.00
Output  | 0          | 0          | 0          |   0.0 |  0.00
Modify  | 0          | 0          | 0          |   0.0 |  0.00
Other   |            | 2.945e-06  |            |       |100.00

Nlocal:           3072 ave        3072 max        3072 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Nghost:            396 ave         396 max         396 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Neighs:          17082 ave       17082 max       17082 min
Histogram: 1 0 0 0 0 0 0 0 0 0

Total # of neighbors = 17082
Ave neighs/atom = 5.5605469
Neighbor list builds = 0
Dangerous builds = 0
run ${steps}
run 50000
Generated 0 of 0 mixed pair_coeff terms from geometric mixing rule
Per MPI rank memory allocation (min/avg/max) = 48.58 | 48.58 | 48.58 Mbytes
   Step        Atoms       c_ad[1]        c_ad[2]        c_ad[3]        c_ad[4]         KinEng         c_vmax        v_pairs    
         0        3072  0 0 0 0 2.4299313254297109e-13 0.47139356723697928 0
      1000        3072  0 0 0 0 2.4299384818374893e-13 0.47139405945297097 0
      2000        3072  40 40 8.5727079160036871e-16 9.1339324470769557e-17 2.3950856447021657e-13 0.47139455166918359 40
      3000        3072  774 774 1.373254644838374e-14 6.1477830348608222e-15 1.9132011419589206e-13 0.46605688730123801 624
      4000        3072  1604 1604 1.7665656785336636e-14 1.6048598621503208e-14 1.5689254451135468e-13 0.46497617759013149 1343
      5000        3072  2334 2334 1.9979088520549537e-14 2.7724103920899838e-14 1.2993699370131676e-13 0.42912878917920666 2015
      6000        3072  2942 2942 2.0366273877916399e-14 3.8663506086075052e-14 1.087315277084127e-13 0.41602573589849234 2581
      7000        3072  3436 3436 2.1293211472772314e-14 4.8859406509928486e-14 9.0202777240197614e-14 0.41602628656496726 3037
      8000        3072  3895 3895 2.1228323705101289e-14 5.8937876383253256e-14 7.4281508361104695e-14 0.35342463322478923 3469
      9000        3072  4249 4249 2.2291970550249611e-14 6.7960410453147942e-14 6.036648233245917e-14 0.35300511798173101 3801
     10000        3072  4550 4550 2.2254108458976243e-14 7.6115220418789124e-14 4.9885623802633112e-14 0.31344432018554985 4092
     11000        3072  4813 4813 2.2675576154105002e-14 8.4598145103425559e-14 3.909752992215582e-14 0.28642986490336031 4348
     12000        3072  5039 5039 2.276515610918386e-14 9.177178751907147e-14 3.0528707555304721e-14 0.28519906403786183 4569
     13000        3072  5209 5209 2.2876246558590293e-14 9.8098808323927195e-14 2.3838396282231843e-14 0.27673811383597685 4738
     14000        3072  5364 5364 2.2917131348395241e-14 1.0329082947251668e-13 1.8360589551787495e-14 0.26111327548344038 4891
     15000        3072  5513 5513 2.301984752841492e-14 1.0796992571676318e-13 1.3473589790205918e-14 0.25897880263997014 5040
     16000        3072  5624 5624 2.3064887918928631e-14 1.1173591443238825e-13 9.9985051117478185e-15 0.2703179433467906 5149
     17000        3072  5730 5730 2.3140926648795064e-14 1.1520656610871152e-13 6.8024484354749e-15 0.2029001942876045 5254
     18000        3072  5811 5811 2.313234322498573e-14 1.1735654628238014e-13 5.1437153573470891e-15 0.17906254623576032 5335
     19000        3072  5882 5882 2.3298095370343274e-14 1.1901493625002603e-13 3.7539107835151083e-15 0.17002628959888219 5405
     20000        3072  5939 5939 2.3139655054499521e-14 1.2019417814426449e-13 2.8486913418543311e-15 0.17299901104131443 5461
     21000        3072  5978 5978 2.3173859632322802e-14 1.2088837437047494e-13 2.3498331423147656e-15 0.17986806691613849 5499
     22000        3072  6010 6010 2.3240469361796708e-14 1.2140808768001063e-13 1.9895358939990763e-15 0.1758469907265427 5530
     23000        3072  6045 6045 2.3166286927819997e-14 1.218471727237033e-13 1.6566626261005956e-15 0.15518735924593355 5564
     24000        3072  6077 6077 2.3129192557746128e-14 1.2219486528572147e-13 1.3404028113575872e-15 0.12577739075936875 5595
     25000        3072  6102 6102 2.3147134584387098e-14 1.2243106513721365e-13 1.2031592539205091e-15 0.13185049705089139 5620
     26000        3072  6119 6119 2.3241235422816586e-14 1.2260583990794244e-13 1.03465411017216e-15 0.12789706086247712 5637
     27000        3072  6144 6144 2.3184676914992288e-14 1.227809680583663e-13 9.2947732275315233e-16 0.12608186854502337 5662
     28000        3072  6161 6161 2.3222905661281128e-14 1.2290941135006538e-13 8.5636959162257144e-16 0.13583571059447783 5679
     29000        3072  6180 6180 2.3228772270368033e-14 1.2307302718832199e-13 7.2592528737858948e-16 0.09936346908348595 5698
     30000        3072  6193 6193 2.3183187980825413e-14 1.2317098514436312e-13 6.6561643252651195e-16 0.096506348869463937 5711
     31000        3072  6207 6207 2.3190951837040729e-14 1.2325360897762306e-13 5.933085936689001e-16 0.098464167039801889 5724
     32000        3072  6219 6219 2.3198091200244677e-14 1.2332285316827313e-13 5.5425188029034375e-16 0.096823806515646357 5736
     33000        3072  6226 6226 2.3185596540680996e-14 1.2340364962956513e-13 4.9760942969264295e-16 0.089920950803398736 5743
     34000        3072  6237 6237 2.3123705322681848e-14 1.2344999086763222e-13 4.477595690265901e-16 0.089466936215757825 5753
     35000        3072  6246 6246 2.3212451028057725e-14 1.2348538697134725e-13 4.3507579546202792e-16 0.092780045096888086 5761
     36000        3072  6258 6258 2.3156697548281358e-14 1.2353260775982004e-13 4.0858641007887224e-16 0.075737770285028524 5773
     37000        3072  6259 6259 2.3175271048249057e-14 1.2356267507147194e-13 3.8429408278133431e-16 0.07714335555583901 5774
     38000        3072  6267 6267 2.3243068440276152e-14 1.2358092689039855e-13 3.7322580036073487e-16 0.073564681448297031 5782
     39000        3072  6278 6278 2.3153797194457349e-14 1.2363019342673324e-13 3.3561860312469227e-16 0.070757199745014862 5793
     40000        3072  6284 6284 2.3176952470699574e-14 1.2364560118373983e-13 3.4177045345564459e-16 0.072234912321502198 5799
     41000        3072  6292 6292 2.3191780340511382e-14 1.2367435088407387e-13 3.1566164619023485e-16 0.065422013631411757 5807
     42000        3072  6297 6297 2.3121335190565122e-14 1.2369109993540772e-13 3.019418492772584e-16 0.063357892748098013 5812
     43000        3072  6307 6307 2.3150171263010156e-14 1.2372399310774137e-13 2.8179929778345413e-16 0.062419467886350048 5822
     44000        3072  6313 6313 2.3213983714580313e-14 1.2374928334544995e-13 2.724248716229875e-16 0.064858017145862645 5828
     45000        3072  6319 6319 2.3201130934885158e-14 1.23764048138887e-13 2.6498367497400915e-16 0.063265464208281719 5834
     46000        3072  6323 6323 2.3223825857819434e-14 1.237813837467492e-13 2.5545178704195641e-16 0.061696477849398419 5838
     47000        3072  6326 6326 2.311491539520012e-14 1.2379033660818971e-13 2.4570465891167668e-16 0.058530838900617096 5841
     48000        3072  6330 6330 2.3168746003887304e-14 1.2380913194386964e-13 2.4409040858913091e-16 0.069441704064659257 5845
     49000        3072  6339 6339 2.3206956024125344e-14 1.2383002540172652e-13 2.2707317291039767e-16 0.055233506360922939 5854
     50000        3072  6342 6342 2.3176717909338305e-14 1.2384267769076207e-13 2.1436361414302856e-16 0.053095644572552995 5857
Loop time of 98.0026 on 1 procs for 50000 steps with 3072 atoms

92.1% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 88.851     | 88.851     | 88.851     |   0.0 | 90.66
Neigh   | 0.011079   | 0.011079   | 0.011079   |   0.0 |  0.01
Comm    | 0.4655     | 0.4655     | 0.4655     |   0.0 |  0.47
Output  | 0.046901   | 0.046901   | 0.046901   |   0.0 |  0.05
Modify  | 8.007      | 8.007      | 8.007      |   0.0 |  8.17
Other   |            | 0.6215     |            |       |  0.63

Nlocal:           3072 ave        3072 max        3072 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Nghost:            504 ave         504 max         504 min
Histogram: 1 0 0 0 0 0 0 0 0 0
Neighs:          14746 ave       14746 max       14746 min
Histogram: 1 0 0 0 0 0 0 0 0 0

Total # of neighbors = 14746
Ave neighs/atom = 4.8001302
Neighbor list builds = 10
Dangerous builds = 0
if "${write} == 1" then "write_data ${data} nocoeff"
Total wall time: 0:01:38

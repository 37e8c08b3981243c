"""Physical constants and the barge's main data shared by every component (docs/model.md).

Body frame: origin o at the centre of flotation (amidships, on the centreline, at the calm
waterline), x forward, y starboard, z down. The keel is at z = +T, the deck at z = T - D_HULL.
Actuator positions are our choice (the paper gives none); they are defaults of the
propulsion and controller parameters and documented in docs/propulsion.md.
No FMI imports.
"""
RHO_WATER = 1025.0   #: sea water density [kg/m^3]
RHO_AIR = 1.225      #: air density [kg/m^3]
G = 9.81             #: gravitational acceleration [m/s^2]

LPP = 100.0          #: length between perpendiculars = overall length [m]
BEAM = 20.0          #: beam [m]
DRAFT = 4.8          #: design draft [m]
DEPTH = 6.4          #: hull depth, keel to deck [m] (paper mesh: 160 x 0.04 m)

DISPLACEMENT = RHO_WATER * LPP * BEAM * DRAFT   #: mass of the box barge, 9.84e6 [kg]

# Actuator positions in body axes about o [m] (our choice; see docs/propulsion.md)
X_PROPELLER = -48.0   #: propeller disk centre, x [m]
Z_PROPELLER = 2.4     #: propeller shaft depth, z [m]
X_RUDDER = -50.0      #: rudder centre of pressure, x [m]
Z_RUDDER = 2.4        #: rudder centre of pressure, z [m]
X_THRUSTER = 40.0     #: bow (side) thruster, x [m]
Z_THRUSTER = 3.0      #: bow thruster tunnel depth, z [m]

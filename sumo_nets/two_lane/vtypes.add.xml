<?xml version="1.0" encoding="UTF-8"?>
<!-- Vehicle types of the scenario. The emission class is pinned explicitly so
     that SUMO's energy figure does not change with SUMO's default class:
     HBEFA3/PC_G_EU4 is a Euro-4 petrol passenger car, the closest HBEFA3 class
     to the paper's test vehicle (a 2007-2012 Mazda CX-7, petrol).
     Lengths and widths: 5.0 m x 1.8 m, a mid-size passenger car (the paper's
     collision model uses L = half the vehicle length). -->
<additional>
    <!-- CAVs. Under the `sumo` planner SUMO's default models drive them
         (Krauss car following, LC2013 lane changing); under gnep/baseline the
         controller takes them over and these models are switched off.
         maxSpeed is overridden per CAV with its speed preference. -->
    <vType id="cav" vClass="passenger" length="5.00" width="1.80" minGap="2.50"
           accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0.5"
           maxSpeed="17.00" emissionClass="HBEFA3/PC_G_EU4"
           carFollowModel="Krauss" laneChangeModel="LC2013" color="0,120,255"/>
    <!-- The impeding vehicle (IV): SUMO's IDM, maximum speed 5 m/s (paper,
         section III-C). accel/decel are IDM's a and b; the values are the
         paper's comfortable acceleration a0 = 1.15 m/s^2 and deceleration
         b0 = 2.94 m/s^2 of (13). -->
    <vType id="impeding" vClass="passenger" length="5.00" width="1.80" minGap="2.50"
           accel="1.15" decel="2.94" emergencyDecel="9.0" sigma="0.0"
           maxSpeed="5.00" emissionClass="HBEFA3/PC_G_EU4"
           carFollowModel="IDM" laneChangeModel="LC2013" color="40,40,40"/>
</additional>

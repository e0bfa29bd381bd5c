<CompuCell3D Revision="20200518" Version="4.2.4">
    <!-- The contractile protocell model of Uppington, Gobbo, Hauert & Hauser, "Evolving and
         generalising morphologies for locomoting micro-scale robotic agents", J. Micro-Bio
         Robotics (2023).  Parameters: shared/paper/PROTOCELL-MODEL.md (1 pixel = 1 um).
         Per-cell constraints (Volume, Surface, LengthConstraint) are set by the steppables
         (protocellSteppables.py); FPP link targets are updated by them every 10 MCS.
         The lattice holds one walled zone per replicate; `cpm measure` / the replicate runner
         (cpm.evolution) rewrite Dimensions, Steps and the PIF for each genome and zone layout.
         This file's defaults: one 400x400 zone, T = 10 actuation cycles
         (Steps = ((2 + 2) * T + 1) * 100 = 4100), the right-facing hand-crafted genome. -->
    <Metadata>
        <NumberOfProcessors>1</NumberOfProcessors>
        <DebugOutputFrequency>10</DebugOutputFrequency>
    </Metadata>

    <Potts>
        <Dimensions x="400" y="400" z="1"/>
        <Steps id="steps">4100</Steps>
        <Temperature>3.0</Temperature>
        <NeighborOrder>1</NeighborOrder>
        <Boundary_x>NoFlux</Boundary_x>
        <Boundary_y>NoFlux</Boundary_y>
    </Potts>

    <Plugin Name="CellType">
        <CellType TypeId="0" TypeName="Medium"/>
        <CellType Freeze="" TypeId="1" TypeName="Wall"/>
        <CellType TypeId="2" TypeName="Protocell"/>
        <CellType TypeId="3" TypeName="ProtocellPassive"/>
        <CellType TypeId="4" TypeName="ProtocellActiveA"/>
        <CellType TypeId="5" TypeName="ProtocellActiveB"/>
    </Plugin>

    <!-- per-cell targets and lambdas (cell.targetVolume, cell.lambdaVolume ...) -->
    <Plugin Name="Volume"/>
    <Plugin Name="Surface"/>

    <!-- declared by the authors; all lambdaVec are 0, so it never changes an energy -->
    <Plugin Name="ExternalPotential">
        <Algorithm id="Ext Pot Alg">PixelBased</Algorithm>
    </Plugin>

    <Plugin Name="CenterOfMass"/>
    <Plugin Name="NeighborTracker"/>
    <Plugin Name="PixelTracker"/>

    <Plugin Name="Contact">
        <Energy Type1="Medium" Type2="Medium">0.0</Energy>
        <Energy Type1="Medium" Type2="Wall">0.0</Energy>
        <Energy Type1="Medium" Type2="Protocell">50.0</Energy>
        <Energy Type1="Wall" Type2="Wall">10.0</Energy>
        <Energy Type1="Wall" Type2="Protocell">30.0</Energy>
        <Energy Type1="Protocell" Type2="Protocell">200.0</Energy>
        <NeighborOrder>1</NeighborOrder>
    </Plugin>

    <Plugin Name="FocalPointPlasticity">
        <Local/>
        <Parameters Type1="Protocell" Type2="Protocell">
            <Lambda>500</Lambda>
            <ActivationEnergy id="link energy">-0</ActivationEnergy>
            <TargetDistance id="protocell diameter">10</TargetDistance>
            <MaxDistance>100</MaxDistance>
            <MaxNumberOfJunctions>10</MaxNumberOfJunctions>
        </Parameters>
        <NeighborOrder>1</NeighborOrder>
    </Plugin>

    <!-- per cell, set with setLengthConstraintData -->
    <Plugin Name="LengthConstraint"/>

    <!-- CompuCell3D < 4.7 adds the Penalty for a copy that breaks a cell locally; 4.7+ adds 64 -->
    <Plugin Name="Connectivity">
        <Penalty>100000</Penalty>
    </Plugin>

    <!-- no fields: no effect on the dynamics -->
    <Plugin Name="Secretion"/>

    <Steppable Type="PIFInitializer">
        <PIFName>Simulation/protocell.piff</PIFName>
    </Steppable>
</CompuCell3D>

<CompuCell3D Revision="0" Version="4.8.0">
    <!-- A block of linked cells whose per-cell volume targets and FPP link parameters
         are changed over time by a Python steppable (fpp_targetsSteppables.py). -->
    <Potts>
        <Dimensions x="60" y="60" z="1"/>
        <Steps id="steps">600</Steps>
        <Temperature>8</Temperature>
        <NeighborOrder>2</NeighborOrder>
    </Potts>

    <Plugin Name="CellType">
        <CellType TypeId="0" TypeName="Medium"/>
        <CellType TypeId="1" TypeName="Tissue"/>
        <CellType TypeId="2" TypeName="Grower"/>
    </Plugin>

    <!-- no parameters: per-cell targetVolume / lambdaVolume, set by the steppable -->
    <Plugin Name="Volume"/>

    <Plugin Name="Contact">
        <Energy Type1="Medium" Type2="Medium">0</Energy>
        <Energy Type1="Tissue" Type2="Tissue">10</Energy>
        <Energy Type1="Tissue" Type2="Grower">10</Energy>
        <Energy Type1="Grower" Type2="Grower">10</Energy>
        <Energy Type1="Medium" Type2="Tissue">14</Energy>
        <Energy Type1="Medium" Type2="Grower">14</Energy>
        <NeighborOrder>2</NeighborOrder>
    </Plugin>

    <Plugin Name="FocalPointPlasticity">
        <!-- per-link lambda and target distance (setFocalPointPlasticityParameters acts on the energy) -->
        <Local/>
        <Parameters Type1="Tissue" Type2="Tissue">
            <Lambda id="fpp_lambda">5.0</Lambda>
            <ActivationEnergy>-40.0</ActivationEnergy>
            <TargetDistance id="fpp_target">5.0</TargetDistance>
            <MaxDistance>20.0</MaxDistance>
            <MaxNumberOfJunctions>3</MaxNumberOfJunctions>
        </Parameters>
        <Parameters Type1="Tissue" Type2="Grower">
            <Lambda>5.0</Lambda>
            <ActivationEnergy>-40.0</ActivationEnergy>
            <TargetDistance>5.0</TargetDistance>
            <MaxDistance>20.0</MaxDistance>
            <MaxNumberOfJunctions>3</MaxNumberOfJunctions>
        </Parameters>
        <NeighborOrder>1</NeighborOrder>
    </Plugin>

    <Steppable Type="UniformInitializer">
        <Region>
            <BoxMin x="15" y="15" z="0"/>
            <BoxMax x="45" y="45" z="1"/>
            <Gap>0</Gap>
            <Width>5</Width>
            <Types>Tissue,Tissue,Tissue,Grower</Types>
        </Region>
    </Steppable>
</CompuCell3D>

<CompuCell3D Revision="0" Version="4.8.0">
    <Potts>
        <Dimensions x="100" y="100" z="1"/>
        <Steps>600</Steps>
        <Temperature>10.0</Temperature>
        <NeighborOrder>2</NeighborOrder>
    </Potts>

    <Plugin Name="CellType">
        <CellType TypeId="0" TypeName="Medium"/>
        <CellType TypeId="1" TypeName="Condensing"/>
        <CellType TypeId="2" TypeName="NonCondensing"/>
    </Plugin>

    <Plugin Name="Volume"/>

    <Plugin Name="Contact">
        <Energy Type1="Medium" Type2="Medium">0</Energy>
        <Energy Type1="NonCondensing" Type2="NonCondensing">16</Energy>
        <Energy Type1="Condensing" Type2="Condensing">2</Energy>
        <Energy Type1="NonCondensing" Type2="Condensing">11</Energy>
        <Energy Type1="NonCondensing" Type2="Medium">16</Energy>
        <Energy Type1="Condensing" Type2="Medium">16</Energy>
        <NeighborOrder>2</NeighborOrder>
    </Plugin>

    <Plugin Name="CenterOfMass"/>
    <Plugin Name="PixelTracker"/>

    <Steppable Type="BlobInitializer">
        <Region>
            <Center x="50" y="50" z="0"/>
            <Radius>10</Radius>
            <Gap>0</Gap>
            <Width>5</Width>
            <Types>Condensing,NonCondensing</Types>
        </Region>
    </Steppable>
</CompuCell3D>

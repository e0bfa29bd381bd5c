<!-- Cell sorting (Graner & Glazier): two cell types with differential adhesion sort out.
     Run: cpm run models/cellsort/cellsort.xml -->
<CompuCell3D>
  <Potts>
    <Dimensions x="100" y="100" z="1"/>
    <Steps>1000</Steps>
    <Temperature>10</Temperature>
    <NeighborOrder>2</NeighborOrder>
    <RandomSeed>1</RandomSeed>
  </Potts>
  <Plugin Name="CellType">
    <CellType TypeId="0" TypeName="Medium"/>
    <CellType TypeId="1" TypeName="Condensing"/>
    <CellType TypeId="2" TypeName="NonCondensing"/>
  </Plugin>
  <Plugin Name="Volume">
    <TargetVolume>25</TargetVolume>
    <LambdaVolume>2.0</LambdaVolume>
  </Plugin>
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
  <Steppable Type="BlobInitializer">
    <Region>
      <Center x="50" y="50" z="0"/>
      <Radius>40</Radius>
      <Gap>0</Gap>
      <Width>5</Width>
      <Types>Condensing,NonCondensing</Types>
    </Region>
  </Steppable>
</CompuCell3D>

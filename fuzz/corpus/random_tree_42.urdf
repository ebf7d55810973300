<?xml version="1.0"?>
<robot name="random_42">
<link name="world"/>
<link name="base_link"/>
<joint name="j0_fixed" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="0.17792579057270758 -0.18993912726397891 0.16781459856759676" rpy="0.60852751223778012 -0.1701714109510587 -2.5134317017422867"/></joint>
<link name="split"/>
<joint name="j1_fixed" type="fixed"><parent link="base_link"/><child link="split"/><origin xyz="-0.099774833088809231 -0.21427991135030308 0.090533084055605242" rpy="-2.7871482652081983 0.69742971010769128 2.755507971413675"/></joint>
<link name="link2"/>
<joint name="j2_revolute" type="revolute"><parent link="split"/><child link="link2"/><origin xyz="-0.29953274113885042 0.29532693855210557 0.070488904442182435" rpy="0.7015375099325426 -1.5485968634743208 -2.9966871413131244"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link3"/>
<joint name="j3_continuous" type="continuous"><parent link="link2"/><child link="link3"/><origin xyz="0.067111738751378075 -0.21630368250424123 -0.12471321145351989" rpy="-0.83967329022415627 -0.13801019559406505 1.7918134022500607"/><axis xyz="-0.47015203982622 1.9329235437458703 -0.13294840548893938"/><limit effort="1" velocity="4"/></joint>
<link name="link4"/>
<joint name="j4_continuous" type="continuous"><parent link="split"/><child link="link4"/><origin xyz="-0.029700447967668419 -0.29204102516196878 0.26532105257951916" rpy="0.39765158307143822 -0.3599746620954386 -3.041273699782804"/><axis xyz="1 0 0"/><limit effort="1" velocity="4"/></joint>
<link name="link5"/>
<joint name="j5_revolute" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0.10995811458306656 0.065997994009690128 0.19991694793503406" rpy="-2.0523104494776958 -0.34224318862314945 -1.9965695501286753"/><axis xyz="-0.75315570667818066 0.080272083566669039 0.18684110902989426"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link6"/>
<joint name="j6_revolute" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.28175077708875479 0.16507969561623662 0.26369936337458261" rpy="2.4807734067023137 0.30756184738325237 2.6507140026961094"/><axis xyz="-1 0 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link7"/>
<joint name="j7_fixed" type="fixed"><parent link="link6"/><child link="link7"/><origin xyz="-0.1824102817237688 -0.27286362752492993 -0.10480180420523899" rpy="-0.69946122958377976 -0.71832820166628975 2.0655186900022997"/></joint>
<link name="link8"/>
<joint name="j8_revolute" type="revolute"><parent link="link7"/><child link="link8"/><origin xyz="-0.131439292994525 0.025617652517794753 -0.21544546518344446" rpy="1.8987596425253881 -1.3365885725352484 3.0592008352855786"/><axis xyz="0 -1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link9"/>
<joint name="j9_revolute" type="revolute"><parent link="link8"/><child link="link9"/><origin xyz="-0.12390709418821394 -0.29155210582462299 -0.18069455807812584" rpy="1.3279006294481728 0.91161333032755487 0.66576619239106549"/><axis xyz="1 0 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link10"/>
<joint name="j10_revolute" type="revolute"><parent link="link9"/><child link="link10"/><origin xyz="-0.23047856716656911 0.2178620526913963 0.073978875183971393" rpy="-1.0624990480069241 -1.3711218780999912 -1.1876330975773932"/><axis xyz="0.66368940875416937 0.36519114275426245 -0.90111283432919764"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link11"/>
<joint name="j11_revolute" type="revolute"><parent link="link10"/><child link="link11"/><origin xyz="-0.070243875336989531 0.28302725601749412 0.20934829153771209" rpy="1.3931676502404533 -0.82942783809673915 -1.5326679333521653"/><axis xyz="0 -1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="tip_left"/>
<joint name="j12_fixed" type="fixed"><parent link="link11"/><child link="tip_left"/><origin xyz="0.013639695575521337 -0.043475387425534959 -0.28474852464475331" rpy="-2.4636908159802502 -1.4720586268086822 0.85709187963316091"/></joint>
<link name="link13"/>
<joint name="j13_prismatic" type="prismatic"><parent link="tip_left"/><child link="link13"/><origin xyz="-0.11138641115156418 0.0051424159989611248 0.24453988788121139" rpy="-1.5752433781143265 -0.28154035404373429 1.6056751648396406"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link14"/>
<joint name="j14_prismatic" type="prismatic"><parent link="tip_left"/><child link="link14"/><origin xyz="0.26571214369900503 0.059319279446776035 0.11687096165815622" rpy="2.3905499321673895 0.39066975240902102 -1.2840714084718539"/><axis xyz="1.4858423518999424 1.2146883266573161 -1.2537197664208333"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j13_prismatic" multiplier="-1" offset="0"/></joint>
<link name="link15"/>
<joint name="j15_prismatic" type="prismatic"><parent link="split"/><child link="link15"/><origin xyz="-0.10539298660037916 -0.22674722799927363 -0.086221295097457532" rpy="2.5561785242009867 -0.71586765657796958 0.92796441377603223"/><axis xyz="0 -1 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link16"/>
<joint name="j16_fixed" type="fixed"><parent link="link15"/><child link="link16"/><origin xyz="-0.088458688256608103 -0.11713124473662152 -0.20120648969799015" rpy="0.21419015819269266 -0.047658034214542067 1.2091112491416975"/></joint>
<link name="link17"/>
<joint name="j17_fixed" type="fixed"><parent link="link16"/><child link="link17"/><origin xyz="-0.097430896674830611 0.26574582358507326 -0.10607823880832301" rpy="0.11806497799454181 0.6378028666119725 -0.85684045770501405"/></joint>
<link name="link18"/>
<joint name="j18_fixed" type="fixed"><parent link="link17"/><child link="link18"/><origin xyz="-0.1476507523136518 -0.15187436175125923 0.11778256235436291" rpy="1.3337354413277376 -1.1055675190818854 3.1273957347849639"/></joint>
<link name="link19"/>
<joint name="j19_fixed" type="fixed"><parent link="link18"/><child link="link19"/><origin xyz="0.065738598294572084 0.0016074123759681758 -0.26911274640666732" rpy="-1.3908052938547018 1.2826050934685083 -1.6363809065965018"/></joint>
<link name="link20"/>
<joint name="j20_revolute" type="revolute"><parent link="link19"/><child link="link20"/><origin xyz="-0.0063283442243559414 0.29139027438794024 -0.15476683533477226" rpy="1.0815595437747354 0.82190226027303137 -1.6484719015021854"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link21"/>
<joint name="j21_prismatic" type="prismatic"><parent link="link20"/><child link="link21"/><origin xyz="-0.017819621548831963 0.29005388193283771 -0.060705333906198429" rpy="1.9882001369799149 0.93727884437205744 -2.1946063979034878"/><axis xyz="-1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link22"/>
<joint name="j22_revolute" type="revolute"><parent link="link21"/><child link="link22"/><origin xyz="-0.27553491489554577 0.054535767229975975 0.10653861979850922" rpy="-3.0373682572288709 0.037991446147809915 -1.7184777155333322"/><axis xyz="-1 0 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="tip_right"/>
<joint name="j23_fixed" type="fixed"><parent link="link22"/><child link="tip_right"/><origin xyz="-0.24229406919630622 0.26431395674697583 -0.06145678800191668" rpy="0.11153499030863313 1.0609475903479755 1.103893560861765"/></joint>
<link name="link24"/>
<joint name="j24_prismatic" type="prismatic"><parent link="tip_right"/><child link="link24"/><origin xyz="0.1411296744376048 -0.17455702930034975 0.024868784694656764" rpy="1.2301496637146208 -0.8527852682093261 -2.0423184415895892"/><axis xyz="0.22080325426735747 0.11860233127757525 -1.0325908649146285"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link25"/>
<joint name="j25_prismatic" type="prismatic"><parent link="tip_right"/><child link="link25"/><origin xyz="-0.24413834139757037 0.2383294539477796 0.24025083098909258" rpy="0.83630115119666681 -0.50570282642596687 -0.94744421470940265"/><axis xyz="1.386644556863192 1.4252971596057624 -0.38196749436940403"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j24_prismatic" multiplier="-1" offset="0"/></joint>
</robot>

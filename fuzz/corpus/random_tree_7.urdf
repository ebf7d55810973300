<?xml version="1.0"?>
<robot name="random_7">
<link name="world"/>
<link name="base_link"/>
<joint name="j0_fixed" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="-0.1635965550211759 -0.1086166633134821 0.28693373772852254" rpy="-0.27906825447748357 -0.60314568007178693 -1.4836432637779695"/></joint>
<link name="link1"/>
<joint name="j1_fixed" type="fixed"><parent link="base_link"/><child link="link1"/><origin xyz="-0.048376673543073553 -0.29045378450279508 0.016658874764090781" rpy="2.3172478902523177 -0.53143417472719778 -0.67266330816952991"/></joint>
<link name="link2"/>
<joint name="j2_fixed" type="fixed"><parent link="link1"/><child link="link2"/><origin xyz="-0.12711263969433534 0.24575611627739632 -0.17196878762533443" rpy="-0.30081405536673622 1.3546736757274387 -2.9851461969256463"/></joint>
<link name="link3"/>
<joint name="j3_continuous" type="continuous"><parent link="link2"/><child link="link3"/><origin xyz="0.27007769647821239 -0.16181826989381184 0.029093949986722233" rpy="2.5706293569534693 -1.1524321775515689 0.14710556993116647"/><axis xyz="-1 0 0"/></joint>
<link name="link4"/>
<joint name="j4_continuous" type="continuous"><parent link="link3"/><child link="link4"/><origin xyz="-0.019348284575153762 -0.17709054489147749 -0.0055404651701491886" rpy="-0.80183064729860065 -0.070996368245082736 -0.84263555542010515"/><axis xyz="0 0 1"/></joint>
<link name="split"/>
<joint name="j5_fixed" type="fixed"><parent link="link4"/><child link="split"/><origin xyz="0.27474823702620077 -0.1922538628363058 -0.21437055311548173" rpy="-2.616895801524572 0.14839351902549855 -1.1924904932592317"/></joint>
<link name="link6"/>
<joint name="j6_revolute" type="revolute"><parent link="split"/><child link="link6"/><origin xyz="-0.13036816544028937 0.25259612585003738 -0.039994702004954252" rpy="-0.51046338476808761 1.527515059664182 1.8445547059761973"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link7"/>
<joint name="j7_continuous" type="continuous"><parent link="link6"/><child link="link7"/><origin xyz="0.14467132678394742 -0.04657557574561718 -0.044127856590232557" rpy="0.84433361705881727 0.071961949481715637 -0.53478715025802925"/><axis xyz="0 -1 0"/><limit effort="1" velocity="4"/></joint>
<link name="link8"/>
<joint name="j8_fixed" type="fixed"><parent link="split"/><child link="link8"/><origin xyz="0.12563663405918069 0.014607356784176372 0.11769627686840886" rpy="2.8617918941055733 0.57464081453445726 -2.8077752288214439"/></joint>
<link name="link9"/>
<joint name="j9_fixed" type="fixed"><parent link="link8"/><child link="link9"/><origin xyz="0.089471311165325251 0.034448117147096613 0.22111894556811829" rpy="-2.2391512262589868 -0.16366332817759813 1.0004924566592204"/></joint>
<link name="link10"/>
<joint name="j10_continuous" type="continuous"><parent link="link9"/><child link="link10"/><origin xyz="0.20313998281603821 0.019534556772249377 -0.27621234245941967" rpy="-2.5409304884194577 0.93900623949870865 -0.61331121619752071"/><axis xyz="0 1 0"/></joint>
<link name="link11"/>
<joint name="j11_revolute" type="revolute"><parent link="link10"/><child link="link11"/><origin xyz="-0.06169331306716061 0.17149001569027345 0.27080168405065802" rpy="-1.5208160737955154 0.062460142066251528 2.3128628080788527"/><axis xyz="0.089560520331712024 -0.15747883160598053 1.1128544172262793"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link12"/>
<joint name="j12_prismatic" type="prismatic"><parent link="link11"/><child link="link12"/><origin xyz="0.10495126040612936 0.18028742916082152 0.26346681359245089" rpy="-2.8861446642376571 1.1802075383451676 -1.4038956174373349"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link13"/>
<joint name="j13_revolute" type="revolute"><parent link="link12"/><child link="link13"/><origin xyz="-0.060896528447499348 0.20497778687401333 0.17203835306882126" rpy="0.88455350536766741 -0.012512786665708301 -0.16929535156001324"/><axis xyz="-0.28918067601115016 0.39941773930897684 0.91264515438843441"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link14"/>
<joint name="j14_fixed" type="fixed"><parent link="link13"/><child link="link14"/><origin xyz="0.15466821377462162 0.0080406027977143243 -0.19294454720702814" rpy="-0.67857423592588362 1.3810213932173541 -1.8037858007119236"/></joint>
<link name="link15"/>
<joint name="j15_prismatic" type="prismatic"><parent link="link14"/><child link="link15"/><origin xyz="-0.0578108552925609 0.052032552216451575 -0.18840066707574635" rpy="1.9623802393955283 0.25398962881607412 -0.33343264276939816"/><axis xyz="0 1 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link16"/>
<joint name="j16_revolute" type="revolute"><parent link="link15"/><child link="link16"/><origin xyz="0.044917554530911882 -0.19828576407138027 0.16933808913722026" rpy="2.2429439900832731 -1.4650056864159395 0.20511334210525223"/><axis xyz="0.09036440569623494 -0.049790063896086423 -0.94787406802712137"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="tip_left"/>
<joint name="j17_fixed" type="fixed"><parent link="link16"/><child link="tip_left"/><origin xyz="0.016371472669174134 0.29067943778960509 0.074054072318950087" rpy="0.8140302105432432 1.2879678374217289 2.9060956395774591"/></joint>
<link name="link18"/>
<joint name="j18_prismatic" type="prismatic"><parent link="tip_left"/><child link="link18"/><origin xyz="0.051059882786871631 -0.20106135464716582 -0.065044008288769661" rpy="2.7932210134543984 -0.49200111202479963 1.2884951308007673"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link19"/>
<joint name="j19_prismatic" type="prismatic"><parent link="tip_left"/><child link="link19"/><origin xyz="-0.13107970927894766 0.18472250821815675 -0.27314024569535172" rpy="-3.0899668482971951 -0.434744131685392 -2.7418420450872474"/><axis xyz="1.9971882553300691 0.071120303145787211 -0.68953342873163526"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j18_prismatic" multiplier="-1" offset="0"/></joint>
<link name="link20"/>
<joint name="j20_fixed" type="fixed"><parent link="split"/><child link="link20"/><origin xyz="0.040059846559593472 -0.17087523865496218 -0.29292552839060909" rpy="-1.2615673546062545 -1.4483451440607444 2.9921396859543421"/></joint>
<link name="link21"/>
<joint name="j21_fixed" type="fixed"><parent link="link20"/><child link="link21"/><origin xyz="-0.29365205454386961 0.19838419646095246 0.25596776357945999" rpy="-0.260101983102004 0.8527612802773179 2.3008964161381971"/></joint>
<link name="link22"/>
<joint name="j22_continuous" type="continuous"><parent link="link21"/><child link="link22"/><origin xyz="0.22357630806802434 -0.28565818594126224 -0.13704286531622312" rpy="-1.399770641939396 -1.1918183768767803 2.5805887140227282"/><axis xyz="-1.1446156706377497 -0.70480438911117527 0.95957168477712163"/><limit effort="1" velocity="4"/></joint>
<link name="link23"/>
<joint name="j23_fixed" type="fixed"><parent link="link22"/><child link="link23"/><origin xyz="0.1176131662099761 0.016041038350398294 -0.18090536466040449" rpy="0.94539334226718452 0.030713751720078983 1.1877555732368477"/></joint>
<link name="link24"/>
<joint name="j24_fixed" type="fixed"><parent link="link23"/><child link="link24"/><origin xyz="-0.18449507198667692 -0.087293389285432413 -0.072974323053884085" rpy="-1.8454603914419558 1.3154137697102588 2.06147270868694"/></joint>
<link name="link25"/>
<joint name="j25_revolute" type="revolute"><parent link="link24"/><child link="link25"/><origin xyz="-0.078308450506511584 -0.16039734308683271 -0.02935283763888373" rpy="-1.40544058642011 0.0056765127032099042 2.6552939575376513"/><axis xyz="1 0 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link26"/>
<joint name="j26_revolute" type="revolute"><parent link="link25"/><child link="link26"/><origin xyz="-0.19381653187096187 0.023055500573798238 0.022809715534367635" rpy="0.073950743064059229 -0.80994691861828283 -3.1027831383991553"/><axis xyz="-0.84968023212508603 0.68947685924331159 0.84819515875979734"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link27"/>
<joint name="j27_continuous" type="continuous"><parent link="link26"/><child link="link27"/><origin xyz="-0.21184180802607533 0.28408534277417374 0.27323007057933157" rpy="-0.47359171434624286 0.29417034088184357 -2.8925989763353148"/><axis xyz="0 1 0"/></joint>
<link name="link28"/>
<joint name="j28_fixed" type="fixed"><parent link="link27"/><child link="link28"/><origin xyz="0.13276556066499257 -0.1394472261467247 -0.18906251055732115" rpy="1.9500304050172392 -1.2848050409020126 -2.3268542677395865"/></joint>
<link name="link29"/>
<joint name="j29_continuous" type="continuous"><parent link="link28"/><child link="link29"/><origin xyz="-0.030241555148935194 -0.066202136795649749 0.097107447794956517" rpy="-3.0757226554292769 -0.74920996464569689 1.5848473326433208"/><axis xyz="0.51820068614323445 -1.03190956481203 1.1416828813948405"/></joint>
<link name="link30"/>
<joint name="j30_fixed" type="fixed"><parent link="link29"/><child link="link30"/><origin xyz="0.19636579862307552 0.04842322445062297 -0.12637631425434834" rpy="0.083210763254561615 0.40479861529781819 -1.5168269212573793"/></joint>
<link name="link31"/>
<joint name="j31_prismatic" type="prismatic"><parent link="link30"/><child link="link31"/><origin xyz="-0.047247776849209465 0.23540247501988454 0.20128113964415539" rpy="-2.5173738169427273 0.45947083188452387 -1.190697767719058"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="tip_right"/>
<joint name="j32_fixed" type="fixed"><parent link="link31"/><child link="tip_right"/><origin xyz="0.23413091168097031 -0.17789471817072969 -0.12533384396821276" rpy="0.29675479598390631 0.67949709285180271 0.11532295945086142"/></joint>
<link name="link33"/>
<joint name="j33_prismatic" type="prismatic"><parent link="tip_right"/><child link="link33"/><origin xyz="0.14014938208198793 -0.26461627967162893 0.05173867625466342" rpy="0.52021019537874458 0.40230512911173166 1.3520290301740518"/><axis xyz="-1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link34"/>
<joint name="j34_prismatic" type="prismatic"><parent link="tip_right"/><child link="link34"/><origin xyz="0.29113179183237919 -0.23057157079791848 -0.26843895558680525" rpy="1.461606597168426 -0.40565846499637592 -0.87044059127109275"/><axis xyz="0.25188336696152769 0.49652126834475796 0.76677204378786357"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j33_prismatic" multiplier="-1" offset="0"/></joint>
</robot>

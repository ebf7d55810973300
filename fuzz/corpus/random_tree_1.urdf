<?xml version="1.0"?>
<robot name="random_1">
<link name="world"/>
<link name="base_link"/>
<joint name="j0_fixed" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="0.29831088493815933 0.25953441682089928 -0.22312533133661638" rpy="3.1355640344587341 -0.82910093326303336 -0.64980246185427537"/></joint>
<link name="split"/>
<joint name="j1_fixed" type="fixed"><parent link="base_link"/><child link="split"/><origin xyz="0.10184762426822826 0.26132344362280807 0.20778655100690438" rpy="-1.173237119022049 0.077120328118123097 -0.35529594681465337"/></joint>
<link name="link2"/>
<joint name="j2_revolute" type="revolute"><parent link="split"/><child link="link2"/><origin xyz="-0.16225366785031031 0.020648344330590349 0.24837721353449868" rpy="-0.26889011357064396 -0.21771686265829726 2.7591213092998941"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link3"/>
<joint name="j3_continuous" type="continuous"><parent link="link2"/><child link="link3"/><origin xyz="0.18044673992950322 0.28095694320033821 -0.11194548907651228" rpy="1.2083986410752674 1.1824613766073302 2.4793867936545246"/><axis xyz="1.3184134588437568 -0.9078000904628496 -1.7630272114930392"/></joint>
<link name="link4"/>
<joint name="j4_fixed" type="fixed"><parent link="split"/><child link="link4"/><origin xyz="-0.047335427497551007 0.27473371927696105 0.019899173650674704" rpy="1.2055994557397685 -0.5795747290134069 1.1718198696776199"/></joint>
<link name="link5"/>
<joint name="j5_prismatic" type="prismatic"><parent link="link4"/><child link="link5"/><origin xyz="-0.28902703187253248 0.1500865874394082 0.29331665257327677" rpy="1.5592707861905697 -0.68975554083427582 1.817595650098544"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link6"/>
<joint name="j6_fixed" type="fixed"><parent link="link5"/><child link="link6"/><origin xyz="-0.031263885264280589 0.24515730274877121 -0.12383151402284777" rpy="-1.3334468450404959 -1.162299529141922 -3.0199064642867226"/></joint>
<link name="link7"/>
<joint name="j7_fixed" type="fixed"><parent link="link6"/><child link="link7"/><origin xyz="0.25011680070480824 0.24626902791833893 -0.12064193343759329" rpy="0.5302325036711828 0.20706874468911576 0.71589556851238945"/></joint>
<link name="link8"/>
<joint name="j8_fixed" type="fixed"><parent link="link7"/><child link="link8"/><origin xyz="0.053583322505914022 0.1198550169720751 -0.23859934170297131" rpy="-0.54000216461445794 0.61072610896293311 -0.53922757295726076"/></joint>
<link name="link9"/>
<joint name="j9_revolute" type="revolute"><parent link="link8"/><child link="link9"/><origin xyz="0.021537845269611843 0.098276789306478443 0.0089334645504084431" rpy="2.7934712558097083 0.2719206740836228 2.5346489732411781"/><axis xyz="-0.20807926809650401 1.5685434743196485 -0.48966261855569537"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link10"/>
<joint name="j10_revolute" type="revolute"><parent link="link9"/><child link="link10"/><origin xyz="0.091379326931017579 -0.083243385805630787 0.042605137314800999" rpy="0.8660521385490102 -1.1739664247284791 1.1950906841989859"/><axis xyz="1.00376974944747 -0.60440664519189014 -0.92028842422810109"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link11"/>
<joint name="j11_prismatic" type="prismatic"><parent link="link10"/><child link="link11"/><origin xyz="-0.043145285721013095 0.27890402961727351 0.098064898980548945" rpy="0.76463675990174906 -1.2103112307240043 2.8242243144357784"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link12"/>
<joint name="j12_revolute" type="revolute"><parent link="link11"/><child link="link12"/><origin xyz="0.26510216876562537 -0.072118025867994387 0.15775204034108117" rpy="1.7064816859219618 -0.62404439188845773 1.71367057815372"/><axis xyz="-0.69342039138737155 0.10823242420203405 1.5437683807769864"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link13"/>
<joint name="j13_revolute" type="revolute"><parent link="link12"/><child link="link13"/><origin xyz="0.24512108733933055 0.0740160702864536 -0.29050725542930056" rpy="2.698233721298458 0.59972035965423864 3.1247716346476313"/><axis xyz="1 0 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="tip_left"/>
<joint name="j14_fixed" type="fixed"><parent link="link13"/><child link="tip_left"/><origin xyz="-0.016514975134422016 0.14565889627725853 -0.18482635422620053" rpy="-0.22423741050029838 -0.84709023359723812 0.051820807786925646"/></joint>
<link name="link15"/>
<joint name="j15_prismatic" type="prismatic"><parent link="tip_left"/><child link="link15"/><origin xyz="-0.17485901493292169 -0.27041745242806736 0.011317125341602364" rpy="-2.0591358121413905 -0.3257414118970457 -2.4669965257549604"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link16"/>
<joint name="j16_prismatic" type="prismatic"><parent link="tip_left"/><child link="link16"/><origin xyz="-0.15227335800745379 0.21601677030820424 0.023298639704759847" rpy="0.33189024711714116 1.0745217424399531 -2.3613886916073992"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j15_prismatic" multiplier="-1" offset="0"/></joint>
<link name="link17"/>
<joint name="j17_fixed" type="fixed"><parent link="split"/><child link="link17"/><origin xyz="0.042039994791023313 -0.049244076902568941 -0.079294055621927109" rpy="1.9666054070476791 -0.66048843355736175 1.3659117199094399"/></joint>
<link name="link18"/>
<joint name="j18_continuous" type="continuous"><parent link="link17"/><child link="link18"/><origin xyz="-0.043854105744344105 0.15112378171601454 -0.043312418775569426" rpy="-0.44998659152832649 -0.43383996675620085 -2.1781385438055412"/><axis xyz="0 1 0"/></joint>
<link name="link19"/>
<joint name="j19_fixed" type="fixed"><parent link="link18"/><child link="link19"/><origin xyz="-0.23550352590394996 -0.16457439668728616 0.12779339066934706" rpy="0.37521284681951517 -1.5313505455497562 -2.6893648954300602"/></joint>
<link name="link20"/>
<joint name="j20_fixed" type="fixed"><parent link="link19"/><child link="link20"/><origin xyz="-0.083511146954175594 -0.13521290800048497 -0.25561860121740587" rpy="-2.1856867019580175 -1.0630567410190745 2.7565068948338425"/></joint>
<link name="link21"/>
<joint name="j21_revolute" type="revolute"><parent link="link20"/><child link="link21"/><origin xyz="-0.26998914918349776 0.14457333444340559 -0.12079185425678533" rpy="-1.8575726896534741 1.5134831058197891 2.469425104143165"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="link22"/>
<joint name="j22_revolute" type="revolute"><parent link="link21"/><child link="link22"/><origin xyz="-0.25798671301671477 -0.0081929360926593312 0.063797675792203676" rpy="0.43260634255185837 -0.57377292525811519 3.0700658525436997"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.0" effort="1" velocity="3"/></joint>
<link name="tip_right"/>
<joint name="j23_fixed" type="fixed"><parent link="link22"/><child link="tip_right"/><origin xyz="-0.21238035374603997 0.0052732432326499266 -0.17060983471326321" rpy="2.6165929555696752 -0.11890138084741807 -2.3105328564316205"/></joint>
<link name="link24"/>
<joint name="j24_prismatic" type="prismatic"><parent link="tip_right"/><child link="link24"/><origin xyz="0.15854496751907302 -0.17235978305757729 -0.25544493943969004" rpy="-2.5420558590026454 -1.0612126837658711 -0.90186528479463779"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
<link name="link25"/>
<joint name="j25_prismatic" type="prismatic"><parent link="tip_right"/><child link="link25"/><origin xyz="0.18285273929526671 -0.18393943149457739 0.083676529153857343" rpy="0.15500810875337803 1.3345735916010835 -1.4872502271555701"/><axis xyz="-1 0 0"/><limit lower="-0.2" upper="0.3" effort="1" velocity="1"/><mimic joint="j24_prismatic" multiplier="-1" offset="0"/></joint>
</robot>

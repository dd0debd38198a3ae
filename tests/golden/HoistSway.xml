<?xml version="1.0" encoding="utf-8"?>
<project xmlns="http://www.plcopen.org/xml/tc6_0201">
  <fileHeader companyName="inshape" productName="inshape export" productVersion="0.1.0" creationDateTime="1970-01-01T00:00:00" />
  <contentHeader name="HoistSway">
    <coordinateInfo>
      <fbd><scaling x="1" y="1" /></fbd>
      <ld><scaling x="1" y="1" /></ld>
      <sfc><scaling x="1" y="1" /></sfc>
    </coordinateInfo>
  </contentHeader>
  <types>
    <dataTypes />
    <pous>
      <pou name="HoistSway" pouType="functionBlock">
        <interface>
          <inputVars>
            <variable name="Command"><type><LREAL /></type></variable>
            <variable name="Reset"><type><BOOL /></type></variable>
            <variable name="CableLength"><type><LREAL /></type><initialValue><simpleValue value="4.0" /></initialValue></variable>
          </inputVars>
          <outputVars>
            <variable name="Velocity"><type><LREAL /></type></variable>
            <variable name="Position"><type><LREAL /></type></variable>
            <variable name="PredictedStop"><type><LREAL /></type></variable>
            <variable name="Status"><type><DWORD /></type></variable>
            <variable name="TunedFrequency"><type><LREAL /></type></variable>
          </outputVars>
          <localVars constant="true">
            <variable name="TS"><type><LREAL /></type><initialValue><simpleValue value="0.050000000000000003" /></initialValue></variable>
            <variable name="CAPACITY"><type><LINT /></type><initialValue><simpleValue value="94" /></initialValue></variable>
            <variable name="MAX_COMMAND"><type><LREAL /></type><initialValue><simpleValue value="1000000000000.0" /></initialValue></variable>
            <variable name="JITTER_WINDOW"><type><LINT /></type><initialValue><simpleValue value="5" /></initialValue></variable>
            <variable name="DIP_RETURN_FRACTION"><type><LREAL /></type><initialValue><simpleValue value="0.25" /></initialValue></variable>
            <variable name="MAX_TAPS"><type><DINT /></type><initialValue><simpleValue value="64" /></initialValue></variable>
            <variable name="SLOTS"><type><DINT /></type><initialValue><simpleValue value="10" /></initialValue></variable>
            <variable name="F0"><type><LREAL /></type><initialValue><simpleValue value="0.24920139766438557" /></initialValue></variable>
            <variable name="DAMPING"><type><LREAL /></type><initialValue><simpleValue value="0.0" /></initialValue></variable>
            <variable name="F_MIN"><type><LREAL /></type><initialValue><simpleValue value="0.1762119981696525" /></initialValue></variable>
            <variable name="F_MAX"><type><LREAL /></type><initialValue><simpleValue value="0.35242399633930499" /></initialValue></variable>
            <variable name="PI"><type><LREAL /></type><initialValue><simpleValue value="3.141592653589793" /></initialValue></variable>
            <variable name="GRAVITY"><type><LREAL /></type><initialValue><simpleValue value="9.8066499999999994" /></initialValue></variable>
            <variable name="LENGTH_MIN"><type><LREAL /></type><initialValue><simpleValue value="2.0" /></initialValue></variable>
            <variable name="LENGTH_MAX"><type><LREAL /></type><initialValue><simpleValue value="8.0" /></initialValue></variable>
            <variable name="IMP_A0"><type><array><dimension lower="0" upper="4" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.5" /></value><value><simpleValue value="0.5" /></value><value><simpleValue value="0.81638318349091543" /></value><value><simpleValue value="1.0" /></value><value><simpleValue value="-0.81638318349091543" /></value></arrayValue></initialValue></variable>
            <variable name="IMP_T0"><type><array><dimension lower="0" upper="4" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.0" /></value><value><simpleValue value="2.0064092925890407" /></value><value><simpleValue value="0.0" /></value><value><simpleValue value="2.5886312723644318" /></value><value><simpleValue value="3.1708532521398229" /></value></arrayValue></initialValue></variable>
            <variable name="IMP_BASE"><type><array><dimension lower="0" upper="1" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0" /></value><value><simpleValue value="2" /></value></arrayValue></initialValue></variable>
            <variable name="IMP_COUNT"><type><array><dimension lower="0" upper="1" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="2" /></value><value><simpleValue value="3" /></value></arrayValue></initialValue></variable>
            <variable name="ACCEL_AMP"><type><array><dimension lower="0" upper="2" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.5" /></value><value><simpleValue value="0.4359070741095934" /></value><value><simpleValue value="0.064092925890406605" /></value></arrayValue></initialValue></variable>
            <variable name="ACCEL_DELAY"><type><array><dimension lower="0" upper="2" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0" /></value><value><simpleValue value="40" /></value><value><simpleValue value="41" /></value></arrayValue></initialValue></variable>
            <variable name="DECEL_AMP"><type><array><dimension lower="0" upper="4" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.8162864862921474" /></value><value><simpleValue value="0.22994147228535591" /></value><value><simpleValue value="0.77058002618733068" /></value><value><simpleValue value="-0.47853457665505128" /></value><value><simpleValue value="-0.33827340810978268" /></value></arrayValue></initialValue></variable>
            <variable name="DECEL_DELAY"><type><array><dimension lower="0" upper="4" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0" /></value><value><simpleValue value="51" /></value><value><simpleValue value="52" /></value><value><simpleValue value="63" /></value><value><simpleValue value="64" /></value></arrayValue></initialValue></variable>
          </localVars>
          <localVars>
            <variable name="AU"><type><array><dimension lower="0" upper="127" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="AP"><type><array><dimension lower="0" upper="127" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="ALevel"><type><LREAL /></type></variable>
            <variable name="AAnchor"><type><LINT /></type></variable>
            <variable name="AAnchorLevel"><type><LREAL /></type></variable>
            <variable name="DU"><type><array><dimension lower="0" upper="127" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="DP"><type><array><dimension lower="0" upper="127" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="DLevel"><type><LREAL /></type></variable>
            <variable name="DAnchor"><type><LINT /></type></variable>
            <variable name="DAnchorLevel"><type><LREAL /></type></variable>
            <variable name="K"><type><LINT /></type><initialValue><simpleValue value="-1" /></initialValue></variable>
            <variable name="Steady"><type><LINT /></type></variable>
            <variable name="LastCommand"><type><LREAL /></type></variable>
            <variable name="Pos"><type><LREAL /></type></variable>
            <variable name="PosComp"><type><LREAL /></type></variable>
            <variable name="Peak"><type><LREAL /></type></variable>
            <variable name="Excess"><type><LREAL /></type></variable>
            <variable name="EA"><type><LREAL /></type></variable>
            <variable name="EHeld"><type><LREAL /></type></variable>
            <variable name="ETo"><type><LREAL /></type></variable>
            <variable name="ZeroSign"><type><LREAL /></type></variable>
            <variable name="ZeroSince"><type><LINT /></type></variable>
            <variable name="Resume"><type><BOOL /></type></variable>
            <variable name="Cmd"><type><LREAL /></type></variable>
            <variable name="Prev"><type><LREAL /></type></variable>
            <variable name="DAccel"><type><LREAL /></type></variable>
            <variable name="DDecel"><type><LREAL /></type></variable>
            <variable name="Shrink"><type><LREAL /></type></variable>
            <variable name="Grow"><type><LREAL /></type></variable>
            <variable name="Ideal"><type><LREAL /></type></variable>
            <variable name="Y"><type><LREAL /></type></variable>
            <variable name="YD"><type><LREAL /></type></variable>
            <variable name="StepX"><type><LREAL /></type></variable>
            <variable name="T"><type><LREAL /></type></variable>
            <variable name="V"><type><LREAL /></type></variable>
            <variable name="PK"><type><LREAL /></type></variable>
            <variable name="FS"><type><LREAL /></type></variable>
            <variable name="FA"><type><LREAL /></type></variable>
            <variable name="FD"><type><LREAL /></type></variable>
            <variable name="DM"><type><LREAL /></type></variable>
            <variable name="OB"><type><LREAL /></type></variable>
            <variable name="SG"><type><LREAL /></type></variable>
            <variable name="Back"><type><LREAL /></type></variable>
            <variable name="FromV"><type><LREAL /></type></variable>
            <variable name="Above"><type><LREAL /></type></variable>
            <variable name="Below"><type><LREAL /></type></variable>
            <variable name="YoungDip"><type><LREAL /></type></variable>
            <variable name="Dip"><type><LREAL /></type></variable>
            <variable name="Future"><type><LREAL /></type></variable>
            <variable name="ToAccel"><type><LREAL /></type></variable>
            <variable name="ToDecel"><type><LREAL /></type></variable>
            <variable name="Settled"><type><BOOL /></type></variable>
            <variable name="I"><type><LINT /></type></variable>
            <variable name="J"><type><DINT /></type></variable>
            <variable name="St"><type><DWORD /></type></variable>
            <variable name="SAmp"><type><array><dimension lower="0" upper="511" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="SDelay"><type><array><dimension lower="0" upper="511" /><baseType><DINT /></baseType></array></type></variable>
            <variable name="STaps"><type><array><dimension lower="0" upper="7" /><baseType><DINT /></baseType></array></type></variable>
            <variable name="SMoment"><type><array><dimension lower="0" upper="7" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="SAbsSum"><type><array><dimension lower="0" upper="7" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="SMaxDelay"><type><array><dimension lower="0" upper="7" /><baseType><DINT /></baseType></array></type></variable>
            <variable name="ASwitching"><type><BOOL /></type></variable>
            <variable name="ASwitchIndex"><type><LINT /></type></variable>
            <variable name="AUSwitch"><type><LREAL /></type></variable>
            <variable name="APSwitch"><type><LREAL /></type></variable>
            <variable name="DSwitching"><type><BOOL /></type></variable>
            <variable name="DSwitchIndex"><type><LINT /></type></variable>
            <variable name="DUSwitch"><type><LREAL /></type></variable>
            <variable name="DPSwitch"><type><LREAL /></type></variable>
            <variable name="Loaded"><type><BOOL /></type></variable>
            <variable name="Pending"><type><BOOL /></type></variable>
            <variable name="Requested"><type><LREAL /></type><initialValue><simpleValue value="4.0" /></initialValue></variable>
            <variable name="Rejected"><type><BOOL /></type></variable>
            <variable name="NextSw"><type><BOOL /></type></variable>
            <variable name="VA"><type><DINT /></type></variable>
            <variable name="VR"><type><DINT /></type></variable>
            <variable name="VSw"><type><BOOL /></type></variable>
            <variable name="VSi"><type><LINT /></type></variable>
            <variable name="VU"><type><LREAL /></type></variable>
            <variable name="VP"><type><LREAL /></type></variable>
            <variable name="PW"><type><LREAL /></type></variable>
            <variable name="DD"><type><DINT /></type></variable>
            <variable name="Reach"><type><LINT /></type></variable>
            <variable name="MA"><type><LREAL /></type></variable>
            <variable name="MD"><type><LREAL /></type></variable>
            <variable name="Gain"><type><LREAL /></type></variable>
            <variable name="ShOk"><type><BOOL /></type></variable>
            <variable name="Ok"><type><BOOL /></type></variable>
            <variable name="Found"><type><BOOL /></type></variable>
            <variable name="NewF"><type><LREAL /></type></variable>
            <variable name="Positive"><type><BOOL /></type></variable>
            <variable name="StaysPositive"><type><BOOL /></type></variable>
            <variable name="W"><type><DINT /></type></variable>
            <variable name="GB"><type><DINT /></type></variable>
            <variable name="GN"><type><DINT /></type></variable>
            <variable name="GS"><type><DINT /></type></variable>
            <variable name="GM"><type><DINT /></type></variable>
            <variable name="GI"><type><DINT /></type></variable>
            <variable name="GJ"><type><DINT /></type></variable>
            <variable name="GC"><type><DINT /></type></variable>
            <variable name="GP"><type><DINT /></type></variable>
            <variable name="GK"><type><DINT /></type></variable>
            <variable name="Nearest"><type><DINT /></type></variable>
            <variable name="KK"><type><DINT /></type></variable>
            <variable name="Factor"><type><LREAL /></type></variable>
            <variable name="Omega"><type><LREAL /></type></variable>
            <variable name="Root"><type><LREAL /></type></variable>
            <variable name="Wd"><type><LREAL /></type></variable>
            <variable name="Sigma"><type><LREAL /></type></variable>
            <variable name="Worst"><type><LREAL /></type></variable>
            <variable name="Sum"><type><LREAL /></type></variable>
            <variable name="Mom"><type><LREAL /></type></variable>
            <variable name="Posn"><type><LREAL /></type></variable>
            <variable name="Fr"><type><LREAL /></type></variable>
            <variable name="Part"><type><LREAL /></type></variable>
            <variable name="TRef"><type><LREAL /></type></variable>
            <variable name="Re"><type><LREAL /></type></variable>
            <variable name="Im"><type><LREAL /></type></variable>
            <variable name="G"><type><LREAL /></type></variable>
            <variable name="Tk"><type><LREAL /></type></variable>
            <variable name="Norm0"><type><LREAL /></type></variable>
            <variable name="Norm"><type><LREAL /></type></variable>
            <variable name="Dot"><type><LREAL /></type></variable>
            <variable name="Scale"><type><LREAL /></type></variable>
            <variable name="Gap"><type><LREAL /></type></variable>
            <variable name="Row"><type><LREAL /></type></variable>
            <variable name="GTm"><type><array><dimension lower="0" upper="9" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GKey"><type><array><dimension lower="0" upper="9" /><baseType><DINT /></baseType></array></type></variable>
            <variable name="GVal"><type><array><dimension lower="0" upper="9" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GSplit"><type><array><dimension lower="0" upper="9" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GQ"><type><array><dimension lower="0" upper="39" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GR"><type><array><dimension lower="0" upper="15" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GWanted"><type><array><dimension lower="0" upper="3" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GResid"><type><array><dimension lower="0" upper="3" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="GZ"><type><array><dimension lower="0" upper="3" /><baseType><LREAL /></baseType></array></type></variable>
          </localVars>
        </interface>
        <body>
          <ST>
            <xhtml xmlns="http://www.w3.org/1999/xhtml">
IF Reset OR NOT Loaded THEN (* the shapers at F0 *)
  FOR J := 0 TO 2 DO
    SAmp[0 * MAX_TAPS + J] := ACCEL_AMP[J];
    SDelay[0 * MAX_TAPS + J] := ACCEL_DELAY[J];
  END_FOR;
  STaps[0] := 3;
  Gain := 0.0;
  SMoment[0] := 0.0;
  SAbsSum[0] := 0.0;
  SMaxDelay[0] := 0;
  FOR J := 0 TO STaps[0] - 1 DO
    Gain := Gain + SAmp[0 * MAX_TAPS + J];
    SMoment[0] := SMoment[0] + SAmp[0 * MAX_TAPS + J] * DINT_TO_LREAL(SDelay[0 * MAX_TAPS + J]);
    SAbsSum[0] := SAbsSum[0] + ABS(SAmp[0 * MAX_TAPS + J]);
    IF SDelay[0 * MAX_TAPS + J] &gt; SMaxDelay[0] THEN
      SMaxDelay[0] := SDelay[0 * MAX_TAPS + J];
    END_IF;
  END_FOR;
  ShOk := ABS(Gain - 1.0) &lt;= 1.0E-9;
  FOR J := 0 TO STaps[0] - 1 DO
    SAmp[1 * MAX_TAPS + J] := SAmp[0 * MAX_TAPS + J];
    SDelay[1 * MAX_TAPS + J] := SDelay[0 * MAX_TAPS + J];
  END_FOR;
  STaps[1] := STaps[0];
  SMoment[1] := SMoment[0];
  SAbsSum[1] := SAbsSum[0];
  SMaxDelay[1] := SMaxDelay[0];
  FOR J := 0 TO STaps[0] - 1 DO
    SAmp[4 * MAX_TAPS + J] := SAmp[0 * MAX_TAPS + J];
    SDelay[4 * MAX_TAPS + J] := SDelay[0 * MAX_TAPS + J];
  END_FOR;
  STaps[4] := STaps[0];
  SMoment[4] := SMoment[0];
  SAbsSum[4] := SAbsSum[0];
  SMaxDelay[4] := SMaxDelay[0];
  FOR J := 0 TO 4 DO
    SAmp[2 * MAX_TAPS + J] := DECEL_AMP[J];
    SDelay[2 * MAX_TAPS + J] := DECEL_DELAY[J];
  END_FOR;
  STaps[2] := 5;
  Gain := 0.0;
  SMoment[2] := 0.0;
  SAbsSum[2] := 0.0;
  SMaxDelay[2] := 0;
  FOR J := 0 TO STaps[2] - 1 DO
    Gain := Gain + SAmp[2 * MAX_TAPS + J];
    SMoment[2] := SMoment[2] + SAmp[2 * MAX_TAPS + J] * DINT_TO_LREAL(SDelay[2 * MAX_TAPS + J]);
    SAbsSum[2] := SAbsSum[2] + ABS(SAmp[2 * MAX_TAPS + J]);
    IF SDelay[2 * MAX_TAPS + J] &gt; SMaxDelay[2] THEN
      SMaxDelay[2] := SDelay[2 * MAX_TAPS + J];
    END_IF;
  END_FOR;
  ShOk := ABS(Gain - 1.0) &lt;= 1.0E-9;
  FOR J := 0 TO STaps[2] - 1 DO
    SAmp[3 * MAX_TAPS + J] := SAmp[2 * MAX_TAPS + J];
    SDelay[3 * MAX_TAPS + J] := SDelay[2 * MAX_TAPS + J];
  END_FOR;
  STaps[3] := STaps[2];
  SMoment[3] := SMoment[2];
  SAbsSum[3] := SAbsSum[2];
  SMaxDelay[3] := SMaxDelay[2];
  FOR J := 0 TO STaps[2] - 1 DO
    SAmp[5 * MAX_TAPS + J] := SAmp[2 * MAX_TAPS + J];
    SDelay[5 * MAX_TAPS + J] := SDelay[2 * MAX_TAPS + J];
  END_FOR;
  STaps[5] := STaps[2];
  SMoment[5] := SMoment[2];
  SAbsSum[5] := SAbsSum[2];
  SMaxDelay[5] := SMaxDelay[2];
  ASwitching := FALSE;
  ASwitchIndex := 0;
  AUSwitch := 0.0;
  APSwitch := 0.0;
  ALevel := 0.0;
  AAnchor := 0;
  AAnchorLevel := 0.0;
  FOR J := 0 TO 127 DO
    AU[J] := 0.0;
    AP[J] := 0.0;
  END_FOR;
  DSwitching := FALSE;
  DSwitchIndex := 0;
  DUSwitch := 0.0;
  DPSwitch := 0.0;
  DLevel := 0.0;
  DAnchor := 0;
  DAnchorLevel := 0.0;
  FOR J := 0 TO 127 DO
    DU[J] := 0.0;
    DP[J] := 0.0;
  END_FOR;
  Pending := FALSE;
  Requested := 4.0;
  Rejected := FALSE;
  TunedFrequency := F0;
  Loaded := TRUE;
END_IF;
IF Reset THEN
  ALevel := 0.0;
  AAnchor := 0;
  AAnchorLevel := 0.0;
  FOR J := 0 TO 127 DO
    AU[J] := 0.0;
    AP[J] := 0.0;
  END_FOR;
  DLevel := 0.0;
  DAnchor := 0;
  DAnchorLevel := 0.0;
  FOR J := 0 TO 127 DO
    DU[J] := 0.0;
    DP[J] := 0.0;
  END_FOR;
  K := -1;
  Steady := 0;
  LastCommand := 0.0;
  Pos := 0.0;
  PosComp := 0.0;
  Peak := 0.0;
  Excess := 0.0;
  ZeroSign := 0.0;
  ZeroSince := 0;
  Velocity := 0.0;
  Position := 0.0;
  PredictedStop := 0.0;
  Status := 0;
ELSE
  IF CableLength &lt;&gt; Requested THEN (* retune (NaN never equals: retried, rejected) *)
    Requested := CableLength;
    Rejected := TRUE;
    IF (CableLength &gt;= LENGTH_MIN) AND (CableLength &lt;= LENGTH_MAX) THEN (* Mode::from_cable_length *)
    NewF := SQRT(GRAVITY / CableLength) / (2.0 * PI);
    Ok := (NewF &gt;= F_MIN) AND (NewF &lt;= F_MAX);
    FOR W := 0 TO 1 DO
      IF Ok THEN
        GB := IMP_BASE[W];
        GN := IMP_COUNT[W];
        GS := 6 + W;
        Factor := F0 / NewF;
        Omega := 2.0 * PI * NewF;
        Root := SQRT(1.0 - DAMPING * DAMPING);
        Wd := Omega * Root;
        Sigma := Omega * DAMPING;
        GM := 0;
        Worst := 0.0;
        IF NOT (NewF &gt; 0.0) OR (TS &gt; (1.0 / NewF) / Root / 4.0) THEN (* Mode::damped_period() / 4 *)
          Ok := FALSE;
        END_IF;
      END_IF;
      IF Ok THEN
        FOR GI := 0 TO GN - 1 DO (* Shaper::time_scaled *)
          GTm[GI] := IMP_T0[GB + GI] * Factor;
        END_FOR;
        Sum := 0.0;
        FOR GI := 0 TO GN - 1 DO
          Sum := Sum + IMP_A0[GB + GI];
        END_FOR;
        Mom := 0.0;
        FOR GI := 0 TO GN - 1 DO
          Mom := Mom + IMP_A0[GB + GI] * GTm[GI];
        END_FOR;
        FOR GI := 0 TO GN - 1 DO
          Posn := GTm[GI] / TS;
          IF NOT ((Posn &gt;= 0.0) AND (Posn &lt;= 1.0E9)) THEN
            Ok := FALSE;
          END_IF;
          IF Ok THEN
            (* floor(Posn) whichever way LREAL_TO_DINT rounds; then C round(): half away from zero *)
            GK := LREAL_TO_DINT(Posn);
            IF DINT_TO_LREAL(GK) &gt; Posn THEN
              GK := GK - 1;
            END_IF;
            Nearest := GK;
            IF Posn - DINT_TO_LREAL(GK) &gt;= 0.5 THEN
              Nearest := GK + 1;
            END_IF;
            IF ABS(Posn - DINT_TO_LREAL(Nearest)) &lt; 1.0E-9 THEN (* exact multiples are not split *)
              GK := Nearest;
              Fr := 0.0;
            ELSE
              Fr := Posn - DINT_TO_LREAL(GK);
            END_IF;
            FOR GP := 0 TO 1 DO
              IF (GP = 0) OR (Fr &gt; 0.0) THEN
                KK := GK + GP;
                IF GP = 0 THEN
                  Part := IMP_A0[GB + GI] * (1.0 - Fr);
                ELSE
                  Part := IMP_A0[GB + GI] * Fr;
                END_IF;
                GC := 0;
                FOR GJ := 0 TO GM - 1 DO
                  IF (GC = GJ) AND (GKey[GJ] &lt; KK) THEN
                    GC := GJ + 1;
                  END_IF;
                END_FOR;
                Found := FALSE;
                IF GC &lt; GM THEN
                  IF GKey[GC] = KK THEN
                    Found := TRUE;
                  END_IF;
                END_IF;
                IF Found THEN
                  GVal[GC] := GVal[GC] + Part;
                ELSE
                  FOR GJ := 0 TO GM - GC - 1 DO
                    GKey[GM - GJ] := GKey[GM - GJ - 1];
                    GVal[GM - GJ] := GVal[GM - GJ - 1];
                  END_FOR;
                  GKey[GC] := KK;
                  GVal[GC] := 0.0 + Part;
                  GM := GM + 1;
                END_IF;
              END_IF;
            END_FOR;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
        FOR GJ := GM TO 3 DO
          GKey[GJ] := GKey[GJ - 1] + 1;
          GVal[GJ] := 0.0;
        END_FOR;
        IF GM &lt; 4 THEN
          GM := 4;
        END_IF;
        TRef := GTm[GN - 1]; (* Shaper::duration() *)
        Re := 0.0;
        Im := 0.0;
        FOR GI := 0 TO GN - 1 DO (* detail::vibration_vector *)
          G := IMP_A0[GB + GI] * EXP(Sigma * (GTm[GI] - TRef));
          Re := Re + G * COS(Wd * GTm[GI]);
          Im := Im + G * SIN(Wd * GTm[GI]);
        END_FOR;
        GWanted[0] := Sum;
        GWanted[1] := Mom;
        GWanted[2] := Re;
        GWanted[3] := Im;
        FOR GC := 0 TO GM - 1 DO
          Tk := DINT_TO_LREAL(GKey[GC]) * TS;
          G := EXP(Sigma * (Tk - TRef));
          GQ[GC] := 1.0;
          GQ[SLOTS + GC] := Tk;
          GQ[2 * SLOTS + GC] := G * COS(Wd * Tk);
          GQ[3 * SLOTS + GC] := G * SIN(Wd * Tk);
        END_FOR;
        FOR GI := 0 TO 3 DO
          GResid[GI] := GWanted[GI];
          FOR GC := 0 TO GM - 1 DO
            GResid[GI] := GResid[GI] - GQ[GI * SLOTS + GC] * GVal[GC];
          END_FOR;
        END_FOR;
        FOR GC := 0 TO GM - 1 DO
          GSplit[GC] := GVal[GC];
        END_FOR;
        (* Rows R = Rg^T Q^T (Gram-Schmidt, twice for orthogonality); min-norm delta = Q z, Rg^T z = resid *)
        FOR GI := 0 TO 3 DO
          IF Ok THEN
            Norm0 := 0.0;
            Norm := 0.0;
            FOR GC := 0 TO GM - 1 DO
              Norm0 := Norm0 + GQ[GI * SLOTS + GC] * GQ[GI * SLOTS + GC];
            END_FOR;
            FOR GJ := 0 TO 3 DO
              GR[GJ * 4 + GI] := 0.0;
            END_FOR;
            FOR GP := 0 TO 1 DO
              FOR GJ := 0 TO GI - 1 DO
                Dot := 0.0;
                FOR GC := 0 TO GM - 1 DO
                  Dot := Dot + GQ[GJ * SLOTS + GC] * GQ[GI * SLOTS + GC];
                END_FOR;
                FOR GC := 0 TO GM - 1 DO
                  GQ[GI * SLOTS + GC] := GQ[GI * SLOTS + GC] - Dot * GQ[GJ * SLOTS + GC];
                END_FOR;
                GR[GJ * 4 + GI] := GR[GJ * 4 + GI] + Dot;
              END_FOR;
            END_FOR;
            FOR GC := 0 TO GM - 1 DO
              Norm := Norm + GQ[GI * SLOTS + GC] * GQ[GI * SLOTS + GC];
            END_FOR;
            Norm := SQRT(Norm);
            IF NOT (Norm &gt; 1.0E-13 * SQRT(Norm0)) THEN (* rank deficient *)
              Ok := FALSE;
            ELSE
              GR[GI * 4 + GI] := Norm;
              FOR GC := 0 TO GM - 1 DO
                GQ[GI * SLOTS + GC] := GQ[GI * SLOTS + GC] / Norm;
              END_FOR;
            END_IF;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
        FOR GI := 0 TO 3 DO
          GZ[GI] := GResid[GI];
          FOR GJ := 0 TO GI - 1 DO
            GZ[GI] := GZ[GI] - GR[GJ * 4 + GI] * GZ[GJ];
          END_FOR;
          GZ[GI] := GZ[GI] / GR[GI * 4 + GI];
        END_FOR;
        FOR GC := 0 TO GM - 1 DO
          FOR GI := 0 TO 3 DO
            GVal[GC] := GVal[GC] + GZ[GI] * GQ[GI * SLOTS + GC];
          END_FOR;
        END_FOR;
        (* the constraints after the correction (the C++ check, 1e-9 x (1 + |sum A t|)) *)
        Scale := 1.0 + ABS(Mom);
        FOR GI := 0 TO 3 DO
          Gap := GWanted[GI];
          FOR GC := 0 TO GM - 1 DO
            Tk := DINT_TO_LREAL(GKey[GC]) * TS;
            G := EXP(Sigma * (Tk - TRef));
            IF GI = 0 THEN
              Row := 1.0;
            ELSIF GI = 1 THEN
              Row := Tk;
            ELSIF GI = 2 THEN
              Row := G * COS(Wd * Tk);
            ELSE
              Row := G * SIN(Wd * Tk);
            END_IF;
            Gap := Gap - Row * GVal[GC];
          END_FOR;
          IF ABS(Gap) &gt; Worst THEN
            Worst := ABS(Gap);
          END_IF;
        END_FOR;
        IF NOT (Worst &lt;= 1.0E-9 * Scale) THEN
          Ok := FALSE;
        END_IF;
      END_IF;
      IF Ok THEN (* a positive shaper stays positive, else the plain split (Shaper::digitized) *)
        Positive := TRUE;
        FOR GI := 0 TO GN - 1 DO
          IF NOT (IMP_A0[GB + GI] &gt;= 0.0) THEN
            Positive := FALSE;
          END_IF;
        END_FOR;
        StaysPositive := TRUE;
        FOR GC := 0 TO GM - 1 DO
          IF NOT (GVal[GC] &gt;= 0.0) THEN
            StaysPositive := FALSE;
          END_IF;
        END_FOR;
        IF Positive AND NOT StaysPositive THEN
          FOR GC := 0 TO GM - 1 DO
            GVal[GC] := GSplit[GC];
          END_FOR;
        END_IF;
      END_IF;
      IF Ok THEN (* DigitalShaper::from: the occupied samples, in order *)
        STaps[GS] := 0;
        FOR GC := 0 TO GM - 1 DO
          IF Ok AND ((GKey[GC] = 0) OR (GVal[GC] &lt;&gt; 0.0)) THEN
            IF (STaps[GS] = MAX_TAPS) OR (DINT_TO_LINT(GKey[GC]) &gt; CAPACITY) THEN
              Ok := FALSE;
            ELSE
              SAmp[GS * MAX_TAPS + STaps[GS]] := GVal[GC];
              SDelay[GS * MAX_TAPS + STaps[GS]] := GKey[GC];
              STaps[GS] := STaps[GS] + 1;
            END_IF;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
        Gain := 0.0;
        SMoment[GS] := 0.0;
        SAbsSum[GS] := 0.0;
        SMaxDelay[GS] := 0;
        FOR J := 0 TO STaps[GS] - 1 DO
          Gain := Gain + SAmp[GS * MAX_TAPS + J];
          SMoment[GS] := SMoment[GS] + SAmp[GS * MAX_TAPS + J] * DINT_TO_LREAL(SDelay[GS * MAX_TAPS + J]);
          SAbsSum[GS] := SAbsSum[GS] + ABS(SAmp[GS * MAX_TAPS + J]);
          IF SDelay[GS * MAX_TAPS + J] &gt; SMaxDelay[GS] THEN
            SMaxDelay[GS] := SDelay[GS * MAX_TAPS + J];
          END_IF;
        END_FOR;
        ShOk := ABS(Gain - 1.0) &lt;= 1.0E-9;
        Ok := ShOk;
      END_IF;
    END_FOR;
    IF Ok THEN (* hand over: latest wins *)
      FOR J := 0 TO STaps[6] - 1 DO
        SAmp[4 * MAX_TAPS + J] := SAmp[6 * MAX_TAPS + J];
        SDelay[4 * MAX_TAPS + J] := SDelay[6 * MAX_TAPS + J];
      END_FOR;
      STaps[4] := STaps[6];
      SMoment[4] := SMoment[6];
      SAbsSum[4] := SAbsSum[6];
      SMaxDelay[4] := SMaxDelay[6];
      FOR J := 0 TO STaps[7] - 1 DO
        SAmp[5 * MAX_TAPS + J] := SAmp[7 * MAX_TAPS + J];
        SDelay[5 * MAX_TAPS + J] := SDelay[7 * MAX_TAPS + J];
      END_FOR;
      STaps[5] := STaps[7];
      SMoment[5] := SMoment[7];
      SAbsSum[5] := SAbsSum[7];
      SMaxDelay[5] := SMaxDelay[7];
      Pending := TRUE;
      TunedFrequency := NewF;
    END_IF;
    Rejected := NOT Ok;
    END_IF;
  END_IF;
  St := 0;
  Cmd := Command;
  IF (Cmd &lt;&gt; Cmd) OR (ABS(Cmd) &gt; 1.7976931348623157E308) THEN (* NaN or infinite *)
    St := St OR 16#00000004;
    Cmd := LastCommand;
  ELSIF ABS(Cmd) &gt; MAX_COMMAND THEN
    St := St OR 16#00000040;
    Cmd := LastCommand;
  END_IF;
  (* switches in flight end once no tap can still see the frozen history *)
  Reach := DINT_TO_LINT(MAX(SMaxDelay[1], SMaxDelay[0]));
  IF ASwitching AND (K - ASwitchIndex &gt; Reach) THEN
    ASwitching := FALSE;
  END_IF;
  Reach := DINT_TO_LINT(MAX(SMaxDelay[3], SMaxDelay[2]));
  IF DSwitching AND (K - DSwitchIndex &gt; Reach) THEN
    DSwitching := FALSE;
  END_IF;
  IF Pending THEN
    IF ASwitching OR DSwitching THEN
      St := St OR 16#00000008;
    ELSE
      FOR J := 0 TO STaps[0] - 1 DO
        SAmp[1 * MAX_TAPS + J] := SAmp[0 * MAX_TAPS + J];
        SDelay[1 * MAX_TAPS + J] := SDelay[0 * MAX_TAPS + J];
      END_FOR;
      STaps[1] := STaps[0];
      SMoment[1] := SMoment[0];
      SAbsSum[1] := SAbsSum[0];
      SMaxDelay[1] := SMaxDelay[0];
      FOR J := 0 TO STaps[4] - 1 DO
        SAmp[0 * MAX_TAPS + J] := SAmp[4 * MAX_TAPS + J];
        SDelay[0 * MAX_TAPS + J] := SDelay[4 * MAX_TAPS + J];
      END_FOR;
      STaps[0] := STaps[4];
      SMoment[0] := SMoment[4];
      SAbsSum[0] := SAbsSum[4];
      SMaxDelay[0] := SMaxDelay[4];
      ASwitching := TRUE;
      ASwitchIndex := K;
      AUSwitch := ALevel;
      I := K;
      IF I &lt; AAnchor THEN
        APSwitch := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        APSwitch := AP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      FOR J := 0 TO STaps[2] - 1 DO
        SAmp[3 * MAX_TAPS + J] := SAmp[2 * MAX_TAPS + J];
        SDelay[3 * MAX_TAPS + J] := SDelay[2 * MAX_TAPS + J];
      END_FOR;
      STaps[3] := STaps[2];
      SMoment[3] := SMoment[2];
      SAbsSum[3] := SAbsSum[2];
      SMaxDelay[3] := SMaxDelay[2];
      FOR J := 0 TO STaps[5] - 1 DO
        SAmp[2 * MAX_TAPS + J] := SAmp[5 * MAX_TAPS + J];
        SDelay[2 * MAX_TAPS + J] := SDelay[5 * MAX_TAPS + J];
      END_FOR;
      STaps[2] := STaps[5];
      SMoment[2] := SMoment[5];
      SAbsSum[2] := SAbsSum[5];
      SMaxDelay[2] := SMaxDelay[5];
      DSwitching := TRUE;
      DSwitchIndex := K;
      DUSwitch := DLevel;
      I := K;
      IF I &lt; DAnchor THEN
        DPSwitch := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
      ELSE
        DPSwitch := DP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      Pending := FALSE;
      Steady := 0;
    END_IF;
  END_IF;
  Prev := LastCommand;
  DAccel := 0.0;
  DDecel := 0.0;
  Shrink := 0.0;
  Grow := 0.0;
  IF Prev * Cmd &lt; 0.0 THEN
    Shrink := -Prev;
    Grow := Cmd;
  ELSIF ABS(Cmd) &gt;= ABS(Prev) THEN
    Grow := Cmd - Prev;
  ELSE
    Shrink := Cmd - Prev;
  END_IF;
  (* balanced policy: src/filter.cpp split_balanced *)
  IF Shrink &lt;&gt; 0.0 THEN
    IF Prev &gt; 0.0 THEN
      SG := 1.0;
    ELSIF Prev &lt; 0.0 THEN
      SG := -1.0;
    ELSE
      SG := 0.0;
    END_IF;
    NextSw := Pending;
    Reach := DINT_TO_LINT(MAX(SMaxDelay[1], SMaxDelay[0]));
    IF ASwitching AND (K - ASwitchIndex &lt;= Reach) THEN
      NextSw := FALSE;
    END_IF;
    Reach := DINT_TO_LINT(MAX(SMaxDelay[3], SMaxDelay[2]));
    IF DSwitching AND (K - DSwitchIndex &lt;= Reach) THEN
      NextSw := FALSE;
    END_IF;
    IF NextSw THEN
      VA := 4;
      VR := 0;
      VSw := TRUE;
      VSi := K;
      VU := ALevel;
      I := K;
      IF I &lt; AAnchor THEN
        VP := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        VP := AP[LINT_TO_DINT(I MOD 128)];
      END_IF;
    ELSE
      VA := 0;
      VR := 1;
      VSw := ASwitching;
      VSi := ASwitchIndex;
      VU := AUSwitch;
      VP := APSwitch;
    END_IF;
    IF NextSw THEN
      DM := SMoment[VA] - SMoment[5];
    ELSE
      DM := SMoment[VA] - SMoment[2];
    END_IF;
    IF NOT (DM &gt; 0.0) THEN
      OB := 0.0;
    ELSE
      I := K;
      IF I &lt; AAnchor THEN
        PK := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        PK := AP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      FS := 0.0;
      IF NOT VSw THEN
        FOR J := 0 TO STaps[VA] - 1 DO
          I := K - DINT_TO_LINT(SDelay[VA * MAX_TAPS + J]);
          IF I &lt; AAnchor THEN
            V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
          ELSE
            V := AP[LINT_TO_DINT(I MOD 128)];
          END_IF;
          FS := FS + SAmp[VA * MAX_TAPS + J] * (PK - V);
        END_FOR;
        FA := FS - SMoment[VA] * ALevel;
      ELSE
        FOR J := 0 TO STaps[VR] - 1 DO
          DD := SDelay[VR * MAX_TAPS + J];
          I := K + 1 - DINT_TO_LINT(DD);
          IF I &gt; VSi THEN
            PW := DINT_TO_LREAL(DD) * VU;
          ELSE
            I := I - 1;
            IF I &lt; AAnchor THEN
              PW := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
            ELSE
              PW := AP[LINT_TO_DINT(I MOD 128)];
            END_IF;
            PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
          END_IF;
          FS := FS + SAmp[VR * MAX_TAPS + J] * (PW - DINT_TO_LREAL(DD) * VU);
        END_FOR;
        FOR J := 0 TO STaps[VA] - 1 DO
          DD := SDelay[VA * MAX_TAPS + J];
          I := K - DINT_TO_LINT(DD);
          IF I &lt; AAnchor THEN
            V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
          ELSE
            V := AP[LINT_TO_DINT(I MOD 128)];
          END_IF;
          I := K + 1 - DINT_TO_LINT(DD);
          IF I &gt; VSi THEN
            PW := DINT_TO_LREAL(DD) * VU;
          ELSE
            I := I - 1;
            IF I &lt; AAnchor THEN
              PW := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
            ELSE
              PW := AP[LINT_TO_DINT(I MOD 128)];
            END_IF;
            PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
          END_IF;
          FS := FS + SAmp[VA * MAX_TAPS + J] * (((PK - V) - PW) - DINT_TO_LREAL(DD) * (ALevel - VU));
        END_FOR;
        FA := FS;
      END_IF;
      OB := -SG * FA / DM;
    END_IF;
    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Shrink));
    Excess := MAX(0.0, Excess - Back);
    DAccel := DAccel - SG * Back;
    DDecel := DDecel + (Shrink + SG * Back);
  END_IF;
  Resume := FALSE;
  IF Prev * Cmd &lt; 0.0 THEN
    Excess := 0.0;
    Peak := 0.0;
    ZeroSign := 0.0;
  ELSIF Cmd = 0.0 THEN
    IF Prev &lt;&gt; 0.0 THEN
      ZeroSince := K;
      IF Prev &gt; 0.0 THEN
        SG := 1.0;
      ELSIF Prev &lt; 0.0 THEN
        SG := -1.0;
      ELSE
        SG := 0.0;
      END_IF;
      ZeroSign := SG;
    END_IF;
  ELSIF Prev = 0.0 THEN
    IF Cmd &gt; 0.0 THEN
      SG := 1.0;
    ELSIF Cmd &lt; 0.0 THEN
      SG := -1.0;
    ELSE
      SG := 0.0;
    END_IF;
    Resume := (SG = ZeroSign) AND (K - ZeroSince &lt;= JITTER_WINDOW);
    IF NOT Resume THEN
      Excess := 0.0;
      Peak := 0.0;
    END_IF;
    ZeroSign := 0.0;
  END_IF;
  IF Grow &lt;&gt; 0.0 THEN
    IF Cmd &gt; 0.0 THEN
      SG := 1.0;
    ELSIF Cmd &lt; 0.0 THEN
      SG := -1.0;
    ELSE
      SG := 0.0;
    END_IF;
    FromV := ABS(Cmd) - ABS(Grow);
    Above := MAX(0.0, ABS(Cmd) - MAX(FromV, Peak));
    Below := ABS(Grow) - Above;
    Back := 0.0;
    IF (Below &gt; 0.0) AND NOT Resume THEN
      I := K - JITTER_WINDOW;
      IF I &lt; DAnchor THEN
        V := DAnchorLevel;
      ELSE
        V := DU[LINT_TO_DINT(I MOD 128)];
      END_IF;
      YoungDip := SG * (V - DLevel);
      Dip := Excess + Peak - FromV;
      Back := LIMIT(0.0, MIN(MIN(YoungDip, Dip), DIP_RETURN_FRACTION * Peak), Below);
    END_IF;
    IF Below &gt; 0.0 THEN
      Excess := Excess + (Below - Back);
    END_IF;
    DAccel := DAccel + SG * (ABS(Grow) - Back);
    DDecel := DDecel + SG * Back;
  END_IF;
  Peak := MAX(Peak, ABS(Cmd));
  LastCommand := Cmd;
  K := K + 1;
  IF Cmd = Prev THEN
    Steady := Steady + 1;
  ELSE
    Steady := 0;
  END_IF;
  Settled := (Steady &gt; CAPACITY) AND NOT ASwitching AND NOT DSwitching;
  IF Settled THEN (* re-anchor: exact output, no drift *)
    ALevel := Cmd;
    AAnchor := K + 1;
    AAnchorLevel := ALevel;
    DLevel := 0.0;
    DAnchor := K + 1;
    DAnchorLevel := DLevel;
  ELSE
    ALevel := ALevel + DAccel;
    DLevel := DLevel + DDecel;
    I := K - 1;
    IF I &lt; AAnchor THEN
      V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
    ELSE
      V := AP[LINT_TO_DINT(I MOD 128)];
    END_IF;
    I := K;
    AU[LINT_TO_DINT(I MOD 128)] := ALevel;
    AP[LINT_TO_DINT(I MOD 128)] := V + ALevel;
    I := K - 1;
    IF I &lt; DAnchor THEN
      V := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
    ELSE
      V := DP[LINT_TO_DINT(I MOD 128)];
    END_IF;
    I := K;
    DU[LINT_TO_DINT(I MOD 128)] := DLevel;
    DP[LINT_TO_DINT(I MOD 128)] := V + DLevel;
  END_IF;
  IF Settled THEN
    Ideal := Cmd;
  ELSE
    Y := 0.0;
    IF NOT ASwitching THEN
      FOR J := 0 TO STaps[0] - 1 DO
        I := K - DINT_TO_LINT(SDelay[0 * MAX_TAPS + J]);
        IF I &lt; AAnchor THEN
          V := AAnchorLevel;
        ELSE
          V := AU[LINT_TO_DINT(I MOD 128)];
        END_IF;
        Y := Y + SAmp[0 * MAX_TAPS + J] * V;
      END_FOR;
    ELSE
      FOR J := 0 TO STaps[1] - 1 DO
        I := K - DINT_TO_LINT(SDelay[1 * MAX_TAPS + J]);
        IF I &gt;= ASwitchIndex THEN
          V := AUSwitch;
        ELSE
          IF I &lt; AAnchor THEN
            V := AAnchorLevel;
          ELSE
            V := AU[LINT_TO_DINT(I MOD 128)];
          END_IF;
        END_IF;
        Y := Y + SAmp[1 * MAX_TAPS + J] * V;
      END_FOR;
      FOR J := 0 TO STaps[0] - 1 DO
        I := K - DINT_TO_LINT(SDelay[0 * MAX_TAPS + J]);
        IF I &gt;= ASwitchIndex THEN
        IF I &lt; AAnchor THEN
          V := AAnchorLevel;
        ELSE
          V := AU[LINT_TO_DINT(I MOD 128)];
        END_IF;
          Y := Y + SAmp[0 * MAX_TAPS + J] * (V - AUSwitch);
        END_IF;
      END_FOR;
    END_IF;
    YD := 0.0;
    IF NOT DSwitching THEN
      FOR J := 0 TO STaps[2] - 1 DO
        I := K - DINT_TO_LINT(SDelay[2 * MAX_TAPS + J]);
        IF I &lt; DAnchor THEN
          V := DAnchorLevel;
        ELSE
          V := DU[LINT_TO_DINT(I MOD 128)];
        END_IF;
        YD := YD + SAmp[2 * MAX_TAPS + J] * V;
      END_FOR;
    ELSE
      FOR J := 0 TO STaps[3] - 1 DO
        I := K - DINT_TO_LINT(SDelay[3 * MAX_TAPS + J]);
        IF I &gt;= DSwitchIndex THEN
          V := DUSwitch;
        ELSE
          IF I &lt; DAnchor THEN
            V := DAnchorLevel;
          ELSE
            V := DU[LINT_TO_DINT(I MOD 128)];
          END_IF;
        END_IF;
        YD := YD + SAmp[3 * MAX_TAPS + J] * V;
      END_FOR;
      FOR J := 0 TO STaps[2] - 1 DO
        I := K - DINT_TO_LINT(SDelay[2 * MAX_TAPS + J]);
        IF I &gt;= DSwitchIndex THEN
        IF I &lt; DAnchor THEN
          V := DAnchorLevel;
        ELSE
          V := DU[LINT_TO_DINT(I MOD 128)];
        END_IF;
          YD := YD + SAmp[2 * MAX_TAPS + J] * (V - DUSwitch);
        END_IF;
      END_FOR;
    END_IF;
    Ideal := Y + YD;
  END_IF;
  Y := Ideal;
  (* Neumaier-compensated position *)
  StepX := TS * Y;
  T := Pos + StepX;
  IF ABS(Pos) &gt;= ABS(StepX) THEN
    PosComp := PosComp + ((Pos - T) + StepX);
  ELSE
    PosComp := PosComp + ((StepX - T) + Pos);
  END_IF;
  Pos := T;
  (* predicted stop: src/filter.cpp stop_from *)
  NextSw := Pending;
  Reach := DINT_TO_LINT(MAX(SMaxDelay[1], SMaxDelay[0]));
  IF ASwitching AND (K - ASwitchIndex &lt;= Reach) THEN
    NextSw := FALSE;
  END_IF;
  Reach := DINT_TO_LINT(MAX(SMaxDelay[3], SMaxDelay[2]));
  IF DSwitching AND (K - DSwitchIndex &lt;= Reach) THEN
    NextSw := FALSE;
  END_IF;
  IF NextSw THEN
    VA := 4;
    VR := 0;
    VSw := TRUE;
    VSi := K;
    VU := ALevel;
    I := K;
    IF I &lt; AAnchor THEN
      VP := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
    ELSE
      VP := AP[LINT_TO_DINT(I MOD 128)];
    END_IF;
  ELSE
    VA := 0;
    VR := 1;
    VSw := ASwitching;
    VSi := ASwitchIndex;
    VU := AUSwitch;
    VP := APSwitch;
  END_IF;
  MA := SMoment[VA];
  I := K;
  IF I &lt; AAnchor THEN
    PK := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
  ELSE
    PK := AP[LINT_TO_DINT(I MOD 128)];
  END_IF;
  FS := 0.0;
  IF NOT VSw THEN
    FOR J := 0 TO STaps[VA] - 1 DO
      I := K - DINT_TO_LINT(SDelay[VA * MAX_TAPS + J]);
      IF I &lt; AAnchor THEN
        V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        V := AP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      FS := FS + SAmp[VA * MAX_TAPS + J] * (PK - V);
    END_FOR;
    FA := FS - SMoment[VA] * ALevel;
  ELSE
    FOR J := 0 TO STaps[VR] - 1 DO
      DD := SDelay[VR * MAX_TAPS + J];
      I := K + 1 - DINT_TO_LINT(DD);
      IF I &gt; VSi THEN
        PW := DINT_TO_LREAL(DD) * VU;
      ELSE
        I := I - 1;
        IF I &lt; AAnchor THEN
          PW := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
        ELSE
          PW := AP[LINT_TO_DINT(I MOD 128)];
        END_IF;
        PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
      END_IF;
      FS := FS + SAmp[VR * MAX_TAPS + J] * (PW - DINT_TO_LREAL(DD) * VU);
    END_FOR;
    FOR J := 0 TO STaps[VA] - 1 DO
      DD := SDelay[VA * MAX_TAPS + J];
      I := K - DINT_TO_LINT(DD);
      IF I &lt; AAnchor THEN
        V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        V := AP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      I := K + 1 - DINT_TO_LINT(DD);
      IF I &gt; VSi THEN
        PW := DINT_TO_LREAL(DD) * VU;
      ELSE
        I := I - 1;
        IF I &lt; AAnchor THEN
          PW := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
        ELSE
          PW := AP[LINT_TO_DINT(I MOD 128)];
        END_IF;
        PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
      END_IF;
      FS := FS + SAmp[VA * MAX_TAPS + J] * (((PK - V) - PW) - DINT_TO_LREAL(DD) * (ALevel - VU));
    END_FOR;
    FA := FS;
  END_IF;
  Future := FA;
  ToAccel := -Cmd;
  ToDecel := 0.0;
  IF NextSw THEN
    VA := 5;
    VR := 2;
    VSw := TRUE;
    VSi := K;
    VU := DLevel;
    I := K;
    IF I &lt; DAnchor THEN
      VP := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
    ELSE
      VP := DP[LINT_TO_DINT(I MOD 128)];
    END_IF;
  ELSE
    VA := 2;
    VR := 3;
    VSw := DSwitching;
    VSi := DSwitchIndex;
    VU := DUSwitch;
    VP := DPSwitch;
  END_IF;
  MD := SMoment[VA];
  I := K;
  IF I &lt; DAnchor THEN
    PK := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
  ELSE
    PK := DP[LINT_TO_DINT(I MOD 128)];
  END_IF;
  FS := 0.0;
  IF NOT VSw THEN
    FOR J := 0 TO STaps[VA] - 1 DO
      I := K - DINT_TO_LINT(SDelay[VA * MAX_TAPS + J]);
      IF I &lt; DAnchor THEN
        V := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
      ELSE
        V := DP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      FS := FS + SAmp[VA * MAX_TAPS + J] * (PK - V);
    END_FOR;
    FD := FS - SMoment[VA] * DLevel;
  ELSE
    FOR J := 0 TO STaps[VR] - 1 DO
      DD := SDelay[VR * MAX_TAPS + J];
      I := K + 1 - DINT_TO_LINT(DD);
      IF I &gt; VSi THEN
        PW := DINT_TO_LREAL(DD) * VU;
      ELSE
        I := I - 1;
        IF I &lt; DAnchor THEN
          PW := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
        ELSE
          PW := DP[LINT_TO_DINT(I MOD 128)];
        END_IF;
        PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
      END_IF;
      FS := FS + SAmp[VR * MAX_TAPS + J] * (PW - DINT_TO_LREAL(DD) * VU);
    END_FOR;
    FOR J := 0 TO STaps[VA] - 1 DO
      DD := SDelay[VA * MAX_TAPS + J];
      I := K - DINT_TO_LINT(DD);
      IF I &lt; DAnchor THEN
        V := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
      ELSE
        V := DP[LINT_TO_DINT(I MOD 128)];
      END_IF;
      I := K + 1 - DINT_TO_LINT(DD);
      IF I &gt; VSi THEN
        PW := DINT_TO_LREAL(DD) * VU;
      ELSE
        I := I - 1;
        IF I &lt; DAnchor THEN
          PW := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
        ELSE
          PW := DP[LINT_TO_DINT(I MOD 128)];
        END_IF;
        PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;
      END_IF;
      FS := FS + SAmp[VA * MAX_TAPS + J] * (((PK - V) - PW) - DINT_TO_LREAL(DD) * (DLevel - VU));
    END_FOR;
    FD := FS;
  END_IF;
  Future := Future + FD;
  IF Cmd &lt;&gt; 0.0 THEN
    DM := MA - MD;
    IF Cmd &gt; 0.0 THEN
      SG := 1.0;
    ELSIF Cmd &lt; 0.0 THEN
      SG := -1.0;
    ELSE
      SG := 0.0;
    END_IF;
    IF DM &gt; 0.0 THEN
      OB := -SG * FA / DM;
    ELSE
      OB := 0.0;
    END_IF;
    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Cmd));
  ELSE
    Back := 0.0;
  END_IF;
  IF Cmd &gt; 0.0 THEN
    SG := 1.0;
  ELSIF Cmd &lt; 0.0 THEN
    SG := -1.0;
  ELSE
    SG := 0.0;
  END_IF;
  ToAccel := -SG * Back;
  ToDecel := -Cmd - ToAccel;
  Future := Future - (MA * ToAccel + MD * ToDecel);
  IF Rejected THEN
    St := St OR 16#00000010;
  END_IF;
  Velocity := Y;
  Position := Pos + PosComp;
  PredictedStop := Pos + PosComp + TS * Future;
  Status := St;
END_IF;
</xhtml>
          </ST>
        </body>
      </pou>
    </pous>
  </types>
  <instances>
    <configurations />
  </instances>
</project>

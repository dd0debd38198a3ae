<?xml version="1.0" encoding="utf-8"?>
<project xmlns="http://www.plcopen.org/xml/tc6_0201">
  <fileHeader companyName="inshape" productName="inshape export" productVersion="0.1.0" creationDateTime="1970-01-01T00:00:00" />
  <contentHeader name="CraneSway">
    <coordinateInfo>
      <fbd><scaling x="1" y="1" /></fbd>
      <ld><scaling x="1" y="1" /></ld>
      <sfc><scaling x="1" y="1" /></sfc>
    </coordinateInfo>
  </contentHeader>
  <types>
    <dataTypes />
    <pous>
      <pou name="CraneSway" pouType="functionBlock">
        <interface>
          <inputVars>
            <variable name="Command"><type><LREAL /></type></variable>
            <variable name="Reset"><type><BOOL /></type></variable>
          </inputVars>
          <outputVars>
            <variable name="Velocity"><type><LREAL /></type></variable>
            <variable name="Position"><type><LREAL /></type></variable>
            <variable name="PredictedStop"><type><LREAL /></type></variable>
            <variable name="Status"><type><DWORD /></type></variable>
          </outputVars>
          <localVars constant="true">
            <variable name="TS"><type><LREAL /></type><initialValue><simpleValue value="0.050000000000000003" /></initialValue></variable>
            <variable name="CAPACITY"><type><LINT /></type><initialValue><simpleValue value="32" /></initialValue></variable>
            <variable name="MAX_COMMAND"><type><LREAL /></type><initialValue><simpleValue value="1000000000000.0" /></initialValue></variable>
            <variable name="JITTER_WINDOW"><type><LINT /></type><initialValue><simpleValue value="5" /></initialValue></variable>
            <variable name="DIP_RETURN_FRACTION"><type><LREAL /></type><initialValue><simpleValue value="0.25" /></initialValue></variable>
            <variable name="ACCEL_AMP"><type><array><dimension lower="0" upper="1" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.5" /></value><value><simpleValue value="0.5" /></value></arrayValue></initialValue></variable>
            <variable name="ACCEL_DELAY"><type><array><dimension lower="0" upper="1" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0" /></value><value><simpleValue value="20" /></value></arrayValue></initialValue></variable>
            <variable name="ACCEL_MOMENT"><type><LREAL /></type><initialValue><simpleValue value="10.0" /></initialValue></variable>
            <variable name="DECEL_AMP"><type><array><dimension lower="0" upper="4" /><baseType><LREAL /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0.81601205163733392" /></value><value><simpleValue value="0.20294108507523415" /></value><value><simpleValue value="0.7990229930982321" /></value><value><simpleValue value="-0.32711120651072084" /></value><value><simpleValue value="-0.49086492330007941" /></value></arrayValue></initialValue></variable>
            <variable name="DECEL_DELAY"><type><array><dimension lower="0" upper="4" /><baseType><DINT /></baseType></array></type><initialValue><arrayValue><value><simpleValue value="0" /></value><value><simpleValue value="25" /></value><value><simpleValue value="26" /></value><value><simpleValue value="31" /></value><value><simpleValue value="32" /></value></arrayValue></initialValue></variable>
            <variable name="DECEL_MOMENT"><type><LREAL /></type><initialValue><simpleValue value="1.7763568394002505E-15" /></initialValue></variable>
          </localVars>
          <localVars>
            <variable name="AU"><type><array><dimension lower="0" upper="63" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="AP"><type><array><dimension lower="0" upper="63" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="ALevel"><type><LREAL /></type></variable>
            <variable name="AAnchor"><type><LINT /></type></variable>
            <variable name="AAnchorLevel"><type><LREAL /></type></variable>
            <variable name="DU"><type><array><dimension lower="0" upper="63" /><baseType><LREAL /></baseType></array></type></variable>
            <variable name="DP"><type><array><dimension lower="0" upper="63" /><baseType><LREAL /></baseType></array></type></variable>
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
          </localVars>
        </interface>
        <body>
          <ST>
            <xhtml xmlns="http://www.w3.org/1999/xhtml">
IF Reset THEN
  ALevel := 0.0;
  AAnchor := 0;
  AAnchorLevel := 0.0;
  FOR J := 0 TO 63 DO
    AU[J] := 0.0;
    AP[J] := 0.0;
  END_FOR;
  DLevel := 0.0;
  DAnchor := 0;
  DAnchorLevel := 0.0;
  FOR J := 0 TO 63 DO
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
  St := 0;
  Cmd := Command;
  IF (Cmd &lt;&gt; Cmd) OR (ABS(Cmd) &gt; 1.7976931348623157E308) THEN (* NaN or infinite *)
    St := St OR 16#00000004;
    Cmd := LastCommand;
  ELSIF ABS(Cmd) &gt; MAX_COMMAND THEN
    St := St OR 16#00000040;
    Cmd := LastCommand;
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
    DM := ACCEL_MOMENT - DECEL_MOMENT;
    IF NOT (DM &gt; 0.0) THEN
      OB := 0.0;
    ELSE
      I := K;
      IF I &lt; AAnchor THEN
        PK := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        PK := AP[LINT_TO_DINT(I MOD 64)];
      END_IF;
      FS := 0.0;
      FOR J := 0 TO 1 DO
        I := K - DINT_TO_LINT(ACCEL_DELAY[J]);
        IF I &lt; AAnchor THEN
          V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
        ELSE
          V := AP[LINT_TO_DINT(I MOD 64)];
        END_IF;
        FS := FS + ACCEL_AMP[J] * (PK - V);
      END_FOR;
      FA := FS - ACCEL_MOMENT * ALevel;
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
        V := DU[LINT_TO_DINT(I MOD 64)];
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
  Settled := Steady &gt; CAPACITY;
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
      V := AP[LINT_TO_DINT(I MOD 64)];
    END_IF;
    I := K;
    AU[LINT_TO_DINT(I MOD 64)] := ALevel;
    AP[LINT_TO_DINT(I MOD 64)] := V + ALevel;
    I := K - 1;
    IF I &lt; DAnchor THEN
      V := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
    ELSE
      V := DP[LINT_TO_DINT(I MOD 64)];
    END_IF;
    I := K;
    DU[LINT_TO_DINT(I MOD 64)] := DLevel;
    DP[LINT_TO_DINT(I MOD 64)] := V + DLevel;
  END_IF;
  IF Settled THEN
    Ideal := Cmd;
  ELSE
    Y := 0.0;
    FOR J := 0 TO 1 DO
      I := K - DINT_TO_LINT(ACCEL_DELAY[J]);
      IF I &lt; AAnchor THEN
        V := AAnchorLevel;
      ELSE
        V := AU[LINT_TO_DINT(I MOD 64)];
      END_IF;
      Y := Y + ACCEL_AMP[J] * V;
    END_FOR;
    YD := 0.0;
    FOR J := 0 TO 4 DO
      I := K - DINT_TO_LINT(DECEL_DELAY[J]);
      IF I &lt; DAnchor THEN
        V := DAnchorLevel;
      ELSE
        V := DU[LINT_TO_DINT(I MOD 64)];
      END_IF;
      YD := YD + DECEL_AMP[J] * V;
    END_FOR;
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
  I := K;
  IF I &lt; AAnchor THEN
    PK := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
  ELSE
    PK := AP[LINT_TO_DINT(I MOD 64)];
  END_IF;
  FS := 0.0;
  FOR J := 0 TO 1 DO
    I := K - DINT_TO_LINT(ACCEL_DELAY[J]);
    IF I &lt; AAnchor THEN
      V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
    ELSE
      V := AP[LINT_TO_DINT(I MOD 64)];
    END_IF;
    FS := FS + ACCEL_AMP[J] * (PK - V);
  END_FOR;
  Future := FS - ACCEL_MOMENT * ALevel;
  ToAccel := -Cmd;
  ToDecel := 0.0;
  I := K;
  IF I &lt; DAnchor THEN
    PK := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
  ELSE
    PK := DP[LINT_TO_DINT(I MOD 64)];
  END_IF;
  FS := 0.0;
  FOR J := 0 TO 4 DO
    I := K - DINT_TO_LINT(DECEL_DELAY[J]);
    IF I &lt; DAnchor THEN
      V := LINT_TO_LREAL(I - DAnchor + 1) * DAnchorLevel;
    ELSE
      V := DP[LINT_TO_DINT(I MOD 64)];
    END_IF;
    FS := FS + DECEL_AMP[J] * (PK - V);
  END_FOR;
  FD := FS - DECEL_MOMENT * DLevel;
  Future := Future + FD;
  IF Cmd &lt;&gt; 0.0 THEN
    IF Cmd &gt; 0.0 THEN
      SG := 1.0;
    ELSIF Cmd &lt; 0.0 THEN
      SG := -1.0;
    ELSE
      SG := 0.0;
    END_IF;
    DM := ACCEL_MOMENT - DECEL_MOMENT;
    IF NOT (DM &gt; 0.0) THEN
      OB := 0.0;
    ELSE
      I := K;
      IF I &lt; AAnchor THEN
        PK := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
      ELSE
        PK := AP[LINT_TO_DINT(I MOD 64)];
      END_IF;
      FS := 0.0;
      FOR J := 0 TO 1 DO
        I := K - DINT_TO_LINT(ACCEL_DELAY[J]);
        IF I &lt; AAnchor THEN
          V := LINT_TO_LREAL(I - AAnchor + 1) * AAnchorLevel;
        ELSE
          V := AP[LINT_TO_DINT(I MOD 64)];
        END_IF;
        FS := FS + ACCEL_AMP[J] * (PK - V);
      END_FOR;
      FA := FS - ACCEL_MOMENT * ALevel;
      OB := -SG * FA / DM;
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
  Future := Future - (ACCEL_MOMENT * ToAccel + DECEL_MOMENT * ToDecel);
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

<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN">
<context>
    <name>Cause</name>
    <message>
        <source>E-STOP</source>
        <translation>急停</translation>
    </message>
    <message>
        <source>Hold</source>
        <translation>保持</translation>
    </message>
    <message>
        <source>operator: stop</source>
        <translation>操作员：停止</translation>
    </message>
    <message>
        <source>operator: new targets</source>
        <translation>操作员：新目标</translation>
    </message>
    <message>
        <source>operator: hold</source>
        <translation>操作员：保持</translation>
    </message>
    <message>
        <source>operator: start</source>
        <translation>操作员：启动</translation>
    </message>
    <message>
        <source>operator: acknowledge</source>
        <translation>操作员：确认</translation>
    </message>
    <message>
        <source>operator: pretension</source>
        <translation>操作员：预紧</translation>
    </message>
    <message>
        <source>arm connected</source>
        <translation>机械臂已连接</translation>
    </message>
    <message>
        <source>another sequence was asked for</source>
        <translation>已请求另一个序列</translation>
    </message>
    <message>
        <source>the arm is not running: start it first</source>
        <translation>机械臂未运行：请先启动</translation>
    </message>
    <message>
        <source>a path is being traced: stop it first</source>
        <translation>正在跟踪路径：请先停止</translation>
    </message>
    <message>
        <source>initial status latched without pretension</source>
        <translation>未预紧即锁存初始状态</translation>
    </message>
    <message>
        <source>pretension reached; initial status latched</source>
        <translation>已达到预紧；已锁存初始状态</translation>
    </message>
    <message>
        <source>the arm is not running: pretension and start it first</source>
        <translation>机械臂未运行：请先预紧并启动</translation>
    </message>
    <message>
        <source>a target sequence is running: stop it first</source>
        <translation>目标序列正在运行：请先停止</translation>
    </message>
    <message>
        <source>steering is active: end it first</source>
        <translation>正在实时操控：请先结束</translation>
    </message>
    <message>
        <source>steering is moving the arm: release it before setting joint targets</source>
        <translation>实时操控正在移动机械臂：设置关节目标前请先松开</translation>
    </message>
    <message>
        <source>steering moves the feed: end it before setting the feed</source>
        <translation>实时操控控制着进给：设置进给前请先结束</translation>
    </message>
    <message>
        <source>operator: new joint targets</source>
        <translation>操作员：新关节目标</translation>
    </message>
    <message>
        <source>operator: end</source>
        <translation>操作员：结束</translation>
    </message>
    <message>
        <source>steering is moving the arm: release it before changing the mode</source>
        <translation>实时操控正在移动机械臂：更换模式前请先松开</translation>
    </message>
    <message>
        <source>the new mode could not begin</source>
        <translation>新模式无法开始</translation>
    </message>
    <message>
        <source>operator: another mode</source>
        <translation>操作员：另一种模式</translation>
    </message>
</context>
<context>
    <name>Demo</name>
    <message>
        <source>Pretension: each joint&apos;s three cables are pulled together to the target tension while the angle loop holds the arm straight.</source>
        <translation>预紧：每个关节的三根绳索同时收紧到目标张力，同时角度闭环保持机械臂伸直。</translation>
    </message>
    <message>
        <source>Single joint, α1 0→10° (paper Fig. 10b): cables #1 and #3 pull, #2 follows and keeps its elongation, so its tension is held without a force sensor.</source>
        <translation>单关节 α1 0→10°（论文图 10b）：#1 和 #3 绳为主动绳，#2 为从动绳并保持其伸长量，因此无需力传感器即可保持其张力。</translation>
    </message>
    <message>
        <source>Single joint, β1 0→10°: now #1 pulls and #2, #3 follow.</source>
        <translation>单关节 β1 0→10°：此时 #1 为主动绳，#2、#3 为从动绳。</translation>
    </message>
    <message>
        <source>Single-joint trajectory (Fig. 10c): as the motion reverses, pullers and followers switch roles (watch the P/F letters under the gauges).</source>
        <translation>单关节轨迹（图 10c）：运动反向时主动绳与从动绳互换角色（请看仪表下方的 P/F 字母）。</translation>
    </message>
    <message>
        <source>Six joints, each 0→10° in sequence (Fig. 11): a proximal joint&apos;s motion changes the paths of every distal cable; the law compensates it.</source>
        <translation>六个关节依次 0→10°（图 11）：近端关节的运动会改变所有远端绳索的路径，控制律对此进行补偿。</translation>
    </message>
</context>
<context>
    <name>QObject</name>
    <message>
        <source>Tip camera unavailable: no offscreen OpenGL context could be made.</source>
        <translation>尖端相机不可用：无法创建离屏 OpenGL 上下文。</translation>
    </message>
    <message>
        <source>Tip camera unavailable: OpenGL 3.3 core is needed.</source>
        <translation>尖端相机不可用：需要 OpenGL 3.3 核心模式。</translation>
    </message>
    <message>
        <source>Tip camera unavailable: its shaders did not build (%1).</source>
        <translation>尖端相机不可用：着色器编译失败（%1）。</translation>
    </message>
</context>
<context>
    <name>cdhm::console::ArmConnection</name>
    <message>
        <source>The arm file has no can section (the buses, drives and boards): this arm runs simulated only.</source>
        <translation>机械臂文件没有 can 部分（总线、驱动器和采集板）：该机械臂只能仿真运行。</translation>
    </message>
    <message>
        <source>Not connected: %1</source>
        <translation>未连接：%1</translation>
    </message>
    <message>
        <source>Connecting to the CAN arm on %1 (bus load: %2)</source>
        <translation>正在连接 %1 上的 CAN 机械臂（总线负载：%2）</translation>
    </message>
    <message>
        <source>Connected to the CAN arm on %1</source>
        <translation>已连接 %1 上的 CAN 机械臂</translation>
    </message>
    <message>
        <source>Not connected to %1: %2</source>
        <translation>未能连接 %1：%2</translation>
    </message>
    <message>
        <source>Back on the simulated arm</source>
        <translation>已切回仿真机械臂</translation>
    </message>
    <message>
        <source>The simulated arm did not start either: %1</source>
        <translation>仿真机械臂也未能启动：%1</translation>
    </message>
    <message>
        <source>Disconnected from the CAN arm; on the simulated arm</source>
        <translation>已断开 CAN 机械臂；现在运行在仿真机械臂上</translation>
    </message>
    <message>
        <source>Simulated arm restarted</source>
        <translation>仿真机械臂已重新启动</translation>
    </message>
    <message>
        <source>The simulated arm did not start: %1</source>
        <translation>仿真机械臂未能启动：%1</translation>
    </message>
    <message>
        <source>A connection is under way: wait for it to end.</source>
        <translation>正在连接：请等待其结束。</translation>
    </message>
    <message>
        <source>No arm: the CAN arm on %1 did not connect. Arm → Connect to CAN arm… tries again; Arm → Simulated arm runs the simulated one.</source>
        <translation>未连接机械臂：%1 上的 CAN 机械臂未能连接。“机械臂 → 连接 CAN 机械臂…”可重试；“机械臂 → 仿真机械臂”改为运行仿真机械臂。</translation>
    </message>
</context>
<context>
    <name>cdhm::console::Demo</name>
    <message>
        <source>Demo %1/%2 — %3</source>
        <translation>演示 %1/%2 — %3</translation>
    </message>
    <message>
        <source>the arm was stopped (%1)</source>
        <translation>机械臂已停止（%1）</translation>
    </message>
    <message>
        <source>its experiment was stopped (%1)</source>
        <translation>其实验已停止（%1）</translation>
    </message>
    <message>
        <source>Demo stopped: %1</source>
        <translation>演示已停止：%1</translation>
    </message>
</context>
<context>
    <name>cdhm::console::MainWindow</name>
    <message>
        <source>CDHM operator console — %1</source>
        <translation>CDHM 操作控制台 — %1</translation>
    </message>
    <message>
        <source>Operation</source>
        <translation>操作</translation>
    </message>
    <message>
        <source>Joint targets</source>
        <translation>关节目标</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>控制器</translation>
    </message>
    <message>
        <source>Cables</source>
        <translation>绳索</translation>
    </message>
    <message>
        <source>Live charts</source>
        <translation>实时曲线</translation>
    </message>
    <message>
        <source>Step response</source>
        <translation>阶跃响应</translation>
    </message>
    <message>
        <source>Event log</source>
        <translation>事件日志</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>文件(&amp;F)</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>退出(&amp;Q)</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>视图(&amp;V)</translation>
    </message>
    <message>
        <source>Isometric view</source>
        <translation>等轴测视图</translation>
    </message>
    <message>
        <source>Top view</source>
        <translation>俯视图</translation>
    </message>
    <message>
        <source>Side view</source>
        <translation>侧视图</translation>
    </message>
    <message>
        <source>Restore default layout</source>
        <translation>恢复默认布局</translation>
    </message>
    <message>
        <source>Language</source>
        <translation>语言</translation>
    </message>
    <message>
        <source>Bus load: n/a (simulated arm)</source>
        <translation>总线负载：无（仿真机械臂）</translation>
    </message>
    <message>
        <source>Not recording</source>
        <translation>未记录</translation>
    </message>
    <message>
        <source>State: %1</source>
        <translation>状态：%1</translation>
    </message>
    <message>
        <source>Loop %1 Hz, jitter p99 %2 µs, overruns %3%4</source>
        <translation>控制环 %1 Hz，抖动 p99 %2 µs，超时 %3%4</translation>
    </message>
    <message>
        <source> (real-time priority)</source>
        <translation>（实时优先级）</translation>
    </message>
    <message>
        <source>&amp;Record</source>
        <translation>记录(&amp;R)</translation>
    </message>
    <message>
        <source>Recording not started: %1</source>
        <translation>未开始记录：%1</translation>
    </message>
    <message>
        <source>Recording to %1: %2 rows, %3 dropped</source>
        <translation>正在记录到 %1：%2 行，丢弃 %3</translation>
    </message>
    <message>
        <source>&amp;Arm</source>
        <translation>机械臂(&amp;A)</translation>
    </message>
    <message>
        <source>Connect to CAN arm…</source>
        <translation>连接 CAN 机械臂…</translation>
    </message>
    <message>
        <source>The arm file has no can section: this arm runs simulated only.</source>
        <translation>机械臂文件没有 can 部分：该机械臂只能仿真运行。</translation>
    </message>
    <message>
        <source>Simulated arm</source>
        <translation>仿真机械臂</translation>
    </message>
    <message>
        <source>CAN arm — bus load %1</source>
        <translation>CAN 机械臂 — 总线负载 %1</translation>
    </message>
    <message>
        <source>%1
Bus load: %2</source>
        <translation>%1
总线负载：%2</translation>
    </message>
    <message>
        <source>Connected to the CAN arm on %1. Bus load: %2</source>
        <translation>已连接 %1 上的 CAN 机械臂。总线负载：%2</translation>
    </message>
    <message>
        <source>Not connected to the CAN arm: see the connection dialog</source>
        <translation>未连接 CAN 机械臂：详见连接对话框</translation>
    </message>
    <message>
        <source>On the simulated arm.</source>
        <translation>现在运行在仿真机械臂上。</translation>
    </message>
    <message>
        <source>Trajectory</source>
        <translation>轨迹</translation>
    </message>
    <message>
        <source>&amp;Open recording…</source>
        <translation>打开记录(&amp;O)…</translation>
    </message>
    <message>
        <source>Sensors</source>
        <translation>传感器</translation>
    </message>
    <message>
        <source>Calibrate sensors…</source>
        <translation>传感器标定…</translation>
    </message>
    <message>
        <source>%1 — REPLAY</source>
        <translation>%1 — 回放</translation>
    </message>
    <message>
        <source>%1 — live arm held (replay)</source>
        <translation>%1 — 实时机械臂已保持（回放中）</translation>
    </message>
    <message>
        <source>REPLAY of %1 — the 3D view, gauges and charts show the recording (recording time); the live arm is held. Back to live arm, in the bar below, to operate.</source>
        <translation>回放 %1 — 三维视图、量表和曲线显示的是记录（记录时间）；实时机械臂已保持。要操作，请点击下方栏中的“返回实时机械臂”。</translation>
    </message>
    <message>
        <source>The live arm is held while the recording replays</source>
        <translation>回放记录期间实时机械臂保持不动</translation>
    </message>
    <message>
        <source>CAN arm — no live data for %1 s</source>
        <translation>CAN 机械臂 — %1 s 无实时数据</translation>
    </message>
    <message>
        <source>Steering</source>
        <translation>实时操控</translation>
    </message>
    <message>
        <source>Tip camera: %1 snapshots in the recording</source>
        <translation>尖端相机：记录中有 %1 张快照</translation>
    </message>
    <message>
        <source>Tip camera snapshots not recorded: %1</source>
        <translation>尖端相机快照未记录：%1</translation>
    </message>
    <message>
        <source>Tip camera</source>
        <translation>尖端相机</translation>
    </message>
    <message>
        <source>Open &amp;MCAP recording…</source>
        <translation>打开 &amp;MCAP 记录…</translation>
    </message>
    <message>
        <source>No arm connected</source>
        <translation>未连接机械臂</translation>
    </message>
    <message>
        <source>No arm: the CAN arm did not connect (the Connect dialog says why)</source>
        <translation>未连接机械臂：CAN 机械臂未能连接（原因见连接对话框）</translation>
    </message>
    <message>
        <source>&quot;Home the feed&quot; is ticked: Connect homes it (the feed retracts to its stop).</source>
        <translation>已勾选“若进给机构上电后尚未回零，则先回零”：点击“连接”将使进给机构回零（它会退回到限位挡块）。</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;cdhm-console %1&lt;/b&gt;&lt;/p&gt;&lt;p&gt;Operator console for the cable-driven snake arm.&lt;/p&gt;&lt;p&gt;Arm: %2 (%3)&lt;br&gt;Qt %4&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;cdhm-console %1&lt;/b&gt;&lt;/p&gt;&lt;p&gt;绳驱蛇形臂操作台。&lt;/p&gt;&lt;p&gt;机械臂：%2（%3）&lt;br&gt;Qt %4&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>帮助(&amp;H)</translation>
    </message>
    <message>
        <source>About cdhm-console</source>
        <translation>关于 cdhm-console</translation>
    </message>
    <message>
        <source>cdhm-console %1</source>
        <translation>cdhm-console %1</translation>
    </message>
    <message>
        <source>What running this console needs on this machine:</source>
        <translation>本机运行此操作台所需的条件：</translation>
    </message>
    <message>
        <source>System check…</source>
        <translation>系统检查…</translation>
    </message>
</context>
<context>
    <name>cdhm::console::MonitorControl</name>
    <message>
        <source>Live &amp;monitor…</source>
        <translation>实时&amp;监视器…</translation>
    </message>
    <message>
        <source>Monitor: serving the arm read-only on %1</source>
        <translation>监视器：在 %1 上只读地提供机械臂数据</translation>
    </message>
    <message>
        <source>Monitor: stopped</source>
        <translation>监视器：已停止</translation>
    </message>
    <message>
        <source>Monitor %1: nobody watching</source>
        <translation>监视器 %1：无人观看</translation>
    </message>
    <message numerus="yes">
        <source>Monitor: %n watching</source>
        <translation>
            <numerusform>监视器：%n 人正在观看</numerusform>
        </translation>
    </message>
    <message>
        <source>Live monitor</source>
        <translation>实时监视器</translation>
    </message>
    <message>
        <source>Serve the arm read-only (Foxglove WebSocket)</source>
        <translation>只读地提供机械臂数据（Foxglove WebSocket）</translation>
    </message>
    <message>
        <source>This computer only (loopback)</source>
        <translation>仅本机（回环）</translation>
    </message>
    <message>
        <source>Every network interface</source>
        <translation>所有网络接口</translation>
    </message>
    <message>
        <source>Start at launch</source>
        <translation>启动时开始</translation>
    </message>
    <message>
        <source>Port</source>
        <translation>端口</translation>
    </message>
    <message>
        <source>Listen on</source>
        <translation>监听于</translation>
    </message>
    <message>
        <source>Token file</source>
        <translation>令牌文件</translation>
    </message>
    <message>
        <source>TLS certificate (PEM, optional)</source>
        <translation>TLS 证书（PEM，可选）</translation>
    </message>
    <message>
        <source>TLS key (PEM, optional)</source>
        <translation>TLS 私钥（PEM，可选）</translation>
    </message>
    <message>
        <source>Monitor not started: %1</source>
        <translation>监视器未启动：%1</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>浏览…</translation>
    </message>
</context>
<context>
    <name>cdhm::console::ReplayMode</name>
    <message>
        <source>Cannot open the recording %1: %2</source>
        <translation>无法打开记录 %1：%2</translation>
    </message>
    <message>
        <source>Replaying the recording %1 (%2 cycles, %3 s); Back to live arm returns to the arm</source>
        <translation>正在回放记录 %1（%2 个周期，%3 秒）；点击“返回实时机械臂”回到机械臂</translation>
    </message>
    <message>
        <source>Open recording</source>
        <translation>打开记录</translation>
    </message>
    <message>
        <source>Back to the live arm</source>
        <translation>已返回实时机械臂</translation>
    </message>
    <message>
        <source>Open MCAP recording</source>
        <translation>打开 MCAP 记录</translation>
    </message>
    <message>
        <source>MCAP recordings (*.mcap)</source>
        <translation>MCAP 记录 (*.mcap)</translation>
    </message>
</context>
<context>
    <name>cdhm::monitor::MonitorWorker</name>
    <message>
        <source>Monitor: a TLS handshake failed: %1</source>
        <translation>监视器：TLS 握手失败：%1</translation>
    </message>
    <message>
        <source>Monitor: refused %1: %2</source>
        <translation>监视器：拒绝了 %1：%2</translation>
    </message>
    <message>
        <source>Monitor: %1 is watching</source>
        <translation>监视器：%1 正在观看</translation>
    </message>
    <message>
        <source>Monitor: refused %1 from %2 (read-only)</source>
        <translation>监视器：拒绝了来自 %2 的 %1（只读）</translation>
    </message>
    <message>
        <source>Monitor: %1 left (%2 messages sent, %3 dropped)</source>
        <translation>监视器：%1 已离开（已发送 %2 条消息，丢弃 %3 条）</translation>
    </message>
</context>
<context>
    <name>cdhm::session::Session</name>
    <message>
        <source>Connection failed: %1</source>
        <translation>连接失败：%1</translation>
    </message>
    <message>
        <source>Command dropped: the control thread&apos;s queue is full</source>
        <translation>命令被丢弃：控制线程的队列已满</translation>
    </message>
    <message>
        <source>E-STOP pressed</source>
        <translation>已按下急停</translation>
    </message>
    <message>
        <source>t = %1 s: %2 → %3 (%4)</source>
        <translation>t = %1 s：%2 → %3（%4）</translation>
    </message>
    <message>
        <source>Recording not started: %1</source>
        <translation>未开始记录：%1</translation>
    </message>
    <message>
        <source>Recording to %1</source>
        <translation>正在记录到 %1</translation>
    </message>
    <message>
        <source>Recording stopped: %1 rows written, %2 dropped</source>
        <translation>记录已停止：写入 %1 行，丢弃 %2</translation>
    </message>
    <message>
        <source>Recording error: %1</source>
        <translation>记录错误：%1</translation>
    </message>
    <message>
        <source>CAN log of the recording: %1 frames</source>
        <translation>本次记录的 CAN 日志：%1 帧</translation>
    </message>
    <message>
        <source>joint %1 %2</source>
        <translation>关节 %1 %2</translation>
    </message>
    <message>
        <source>sensor warning: %1 drifts: measured − implied %2° for %3 s</source>
        <translation>传感器警告：%1 漂移：测量值 − 推算值 %2°，持续 %3 s</translation>
    </message>
    <message>
        <source>sensor warning: %1 is stuck: its count did not change while the implied angle moved %2°</source>
        <translation>传感器警告：%1 卡滞：推算角度变化了 %2°，而其计数未变</translation>
    </message>
    <message>
        <source>sensor %1 consistent again (measured − implied %2°)</source>
        <translation>传感器 %1 已恢复一致（测量值 − 推算值 %2°）</translation>
    </message>
    <message>
        <source>t = %1 s: %2</source>
        <translation>t = %1 s：%2</translation>
    </message>
    <message>
        <source>Disconnected</source>
        <translation>未连接</translation>
    </message>
    <message>
        <source>Connected</source>
        <translation>已连接</translation>
    </message>
    <message>
        <source>Pretensioning</source>
        <translation>预紧中</translation>
    </message>
    <message>
        <source>Ready</source>
        <translation>就绪</translation>
    </message>
    <message>
        <source>Running</source>
        <translation>运行中</translation>
    </message>
    <message>
        <source>Holding</source>
        <translation>保持中</translation>
    </message>
    <message>
        <source>Fault</source>
        <translation>故障</translation>
    </message>
    <message>
        <source>E-stopped</source>
        <translation>已急停</translation>
    </message>
    <message>
        <source>Single-joint step (α1 0→10°)</source>
        <translation>单关节阶跃（α1 0→10°）</translation>
    </message>
    <message>
        <source>Single-joint step (β1 0→10°)</source>
        <translation>单关节阶跃（β1 0→10°）</translation>
    </message>
    <message>
        <source>Six-joint sequence (each 0→10°, 2 s apart)</source>
        <translation>六关节序列（依次 0→10°，间隔 2 s）</translation>
    </message>
    <message>
        <source>Single-joint sine (α1 ±10°, 8 s)</source>
        <translation>单关节正弦（α1 ±10°，周期 8 s）</translation>
    </message>
    <message>
        <source>Generator step</source>
        <translation>发生器阶跃</translation>
    </message>
    <message>
        <source>Generator sine</source>
        <translation>发生器正弦</translation>
    </message>
    <message>
        <source>fault: %1</source>
        <translation>故障：%1</translation>
    </message>
    <message>
        <source>t = %1 s: %2 done after %3 s</source>
        <translation>t = %1 s：%2 在 %3 s 后完成</translation>
    </message>
    <message>
        <source>t = %1 s: %2 stopped at %3 s: %4</source>
        <translation>t = %1 s：%2 在 %3 s 时停止：%4</translation>
    </message>
    <message>
        <source>t = %1 s: %2 refused: %3</source>
        <translation>t = %1 s：%2 被拒绝：%3</translation>
    </message>
    <message numerus="yes">
        <source>t = %1 s: %n command(s) asked before the last stop refused</source>
        <translation>
            <numerusform>t = %1 s：拒绝了 %n 条在上次停止之前发出的命令</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>t = %1 s: %n target(s) refused while stopped: acknowledge first</source>
        <translation>
            <numerusform>t = %1 s：停止期间拒绝了 %n 个目标：请先确认</numerusform>
        </translation>
    </message>
    <message>
        <source>t = %1 s: pretension refused: this arm reports no cable tension (its arm file has no motors.current); pretension it beforehand, and enabling latches it as found</source>
        <translation>t = %1 s：拒绝预紧：此机械臂不报告缆绳张力（其机械臂文件没有 motors.current）；请事先预紧，使能时按当前状态锁定</translation>
    </message>
    <message>
        <source>t = %1 s: steering began at feed %2 mm (curvature limit %3 deg/m)</source>
        <translation>t = %1 s：实时操控开始，进给 %2 mm（曲率上限 %3 度/m）</translation>
    </message>
    <message>
        <source>t = %1 s: steering: the feed stopped: %2</source>
        <translation>t = %1 s：实时操控：进给已停止：%2</translation>
    </message>
    <message>
        <source>t = %1 s: steering: the curvature asked for is beyond what the joints can follow: clamped to %2 deg/m</source>
        <translation>t = %1 s：实时操控：请求的曲率超出关节可跟随范围：已限制为 %2 度/m</translation>
    </message>
    <message>
        <source>t = %1 s: steering refused: %2</source>
        <translation>t = %1 s：实时操控被拒绝：%2</translation>
    </message>
    <message>
        <source>t = %1 s: steering: no input for %2 s: released, the feed stops</source>
        <translation>t = %1 s：实时操控：%2 s 无输入：已松开，进给停止</translation>
    </message>
    <message>
        <source>t = %1 s: steering ended: %2</source>
        <translation>t = %1 s：实时操控结束：%2</translation>
    </message>
    <message>
        <source>t = %1 s: %2 began at feed %3 mm</source>
        <translation>t = %1 s：%2开始，进给 %3 mm</translation>
    </message>
    <message>
        <source>tip pointing</source>
        <translation>末端指向</translation>
    </message>
    <message>
        <source>Cartesian jog</source>
        <translation>笛卡尔点动</translation>
    </message>
    <message>
        <source>t = %1 s: virtual fixture: %2</source>
        <translation>t = %1 s：虚拟夹具：%2</translation>
    </message>
    <message>
        <source>expected contact on link %1: %2 N (observer)</source>
        <translation>连杆 %1 上的预期接触：%2 N（观测器）</translation>
    </message>
    <message>
        <source>unexpected contact on link %1: %2 N (observer)</source>
        <translation>连杆 %1 上的意外接触：%2 N（观测器）</translation>
    </message>
    <message>
        <source>cable %1 broke: %2 N of tension lost (observer)</source>
        <translation>绳索 %1 断裂：失去 %2 N 张力（观测器）</translation>
    </message>
    <message>
        <source>cable %1 slipped %2 mm: %3 N of tension lost (observer)</source>
        <translation>绳索 %1 滑移 %2 mm：失去 %3 N 张力（观测器）</translation>
    </message>
    <message>
        <source>; the arm holds</source>
        <translation>；机械臂保持</translation>
    </message>
    <message>
        <source>expected contact on link %1 (a known solid there): %2 N, direction (%3, %4, %5)%6</source>
        <translation>连杆 %1 上的预期接触（该处有已知物体）：%2 N，方向（%3, %4, %5）%6</translation>
    </message>
    <message>
        <source>unexpected contact on link %1: %2 N, direction (%3, %4, %5)%6</source>
        <translation>连杆 %1 上的意外接触：%2 N，方向（%3, %4, %5）%6</translation>
    </message>
    <message>
        <source>cable %1 broke: %2 N of tension lost%3</source>
        <translation>绳索 %1 断裂：失去 %2 N 张力%3</translation>
    </message>
    <message>
        <source>cable %1 slipped %2 mm: %3 N of tension lost%4</source>
        <translation>绳索 %1 滑移 %2 mm：失去 %3 N 张力%4</translation>
    </message>
    <message>
        <source>cable %1 at %2 N, beyond its safe load%3</source>
        <translation>绳索 %1 达到 %2 N，超过其安全载荷%3</translation>
    </message>
    <message>
        <source>observer: the %1 sensor disagrees with the cables (the consistency monitor judges it)</source>
        <translation>观测器：%1 传感器与绳索不一致（由一致性监测判定）</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::ArmViewWidget</name>
    <message>
        <source>3D view unavailable: the &quot;%1&quot; display platform has no OpenGL (run under a display or xvfb-run).</source>
        <translation>三维视图不可用：“%1”显示平台没有 OpenGL（请在有显示器的环境或 xvfb-run 下运行）。</translation>
    </message>
    <message>
        <source>3D view unavailable: no OpenGL context could be created.</source>
        <translation>三维视图不可用：无法创建 OpenGL 上下文。</translation>
    </message>
    <message>
        <source>3D view unavailable: OpenGL %1.%2 found, 3.3 core needed.</source>
        <translation>三维视图不可用：检测到 OpenGL %1.%2，需要 3.3 核心模式。</translation>
    </message>
    <message>
        <source>Fit</source>
        <translation>适应</translation>
    </message>
    <message>
        <source>Isometric</source>
        <translation>等轴测</translation>
    </message>
    <message>
        <source>Top</source>
        <translation>俯视</translation>
    </message>
    <message>
        <source>Side</source>
        <translation>侧视</translation>
    </message>
    <message>
        <source>Follow feed</source>
        <translation>跟随进给</translation>
    </message>
    <message>
        <source>Frame the whole arm (and the path)</source>
        <translation>框住整个机械臂（及路径）</translation>
    </message>
    <message>
        <source>Keep the camera on the arm as the feed moves it</source>
        <translation>进给移动机械臂时相机保持对准机械臂</translation>
    </message>
    <message>
        <source>base</source>
        <translation>基座</translation>
    </message>
    <message>
        <source>link %1</source>
        <translation>连杆 %1</translation>
    </message>
    <message>
        <source>end effector</source>
        <translation>末端执行器</translation>
    </message>
    <message>
        <source>Clearance %1 mm: %2 to %3</source>
        <translation>间隙 %1 mm：%2 与 %3</translation>
    </message>
    <message>
        <source> (held by the virtual fixture)</source>
        <translation>（虚拟夹具保持）</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::BoundedSpinBox</name>
    <message>
        <source>%1 … %2%3</source>
        <translation>%1 … %2%3</translation>
    </message>
    <message>
        <source>Range %1</source>
        <translation>范围 %1</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::CableGaugeWidget</name>
    <message>
        <source>J%1</source>
        <translation>J%1</translation>
    </message>
    <message>
        <source>n/a</source>
        <translation>无</translation>
    </message>
    <message>
        <source>%1 N</source>
        <translation>%1 N</translation>
    </message>
    <message>
        <source>puller</source>
        <translation>主动绳</translation>
    </message>
    <message>
        <source>follower</source>
        <translation>从动绳</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>t = %1 s: cable %2 back within the ±%3 mm band (ε − ε_d %4)</source>
        <translation>t = %1 s：绳索 %2 回到 ±%3 mm 带内（ε − ε_d %4）</translation>
    </message>
    <message>
        <source>t = %1 s: cable %2 %3: ε − ε_d %4, beyond the ±%5 mm band</source>
        <translation>t = %1 s：绳索 %2 %3：ε − ε_d %4，超出 ±%5 mm 带</translation>
    </message>
    <message>
        <source>slackening</source>
        <translation>松弛</translation>
    </message>
    <message>
        <source>over-stretched</source>
        <translation>过度拉伸</translation>
    </message>
    <message>
        <source>No live data for %1 s: the last values, greyed</source>
        <translation>%1 s 无实时数据：显示最后的值（灰色）</translation>
    </message>
    <message>
        <source>Worst: cable %1 (J%2) %3 mm from ε_d    Bars: ε − ε_d, ±%4 mm; green: the ±%5 mm band; red frame: outside it; P puller, F follower</source>
        <translation>最差：绳索 %1（J%2）偏离 ε_d %3 mm    柱：ε − ε_d，±%4 mm；绿色：±%5 mm 带；红框：超出；P 主动，F 从动</translation>
    </message>
    <message>
        <source>Show elongation ε − ε_d (mm)</source>
        <translation>显示伸长量 ε − ε_d（mm）</translation>
    </message>
    <message>
        <source>Show estimated tension (N, the observer)</source>
        <translation>显示估计张力（N，观测器）</translation>
    </message>
    <message>
        <source>Estimated tension: none yet (the observer starts at the initial status: pretension or latch)</source>
        <translation>估计张力：尚无（观测器从初始状态开始：预紧或锁存）</translation>
    </message>
    <message>
        <source>Estimated tension (observer): least cable %1 %2 N, most cable %3 %4 N    Bars: 0–%5 N; line: pretension %6 N; blue under %7 N, red over %5 N</source>
        <translation>估计张力（观测器）：最小 绳索 %1 %2 N，最大 绳索 %3 %4 N    柱：0–%5 N；横线：预紧力 %6 N；低于 %7 N 为蓝色，高于 %5 N 为红色</translation>
    </message>
    <message>
        <source>Cable %1 (joint %2, local #%3)
Hole angle %4°
ε %5 mm (ε_d %6 mm)
Role: %7
Tension %8
Motor %9 mm
Estimated tension (observer) %10</source>
        <translation>绳索 %1（关节 %2，局部 #%3）
孔位角 %4°
ε %5 mm（ε_d %6 mm）
角色：%7
张力 %8
电机 %9 mm
估计张力（观测器）%10</translation>
    </message>
    <message>
        <source>n/a (not measured)</source>
        <translation>无（未测量）</translation>
    </message>
    <message>
        <source>%1 (read from the drive&apos;s current)</source>
        <translation>%1（由驱动器电流读出）</translation>
    </message>
    <message>
        <source>%1 (simulated truth)</source>
        <translation>%1（仿真真值）</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::CalibrationWizard</name>
    <message>
        <source>Sweeping joint %1 of %2 on the simulator…</source>
        <translation>正在仿真器上扫描第 %1 个关节（共 %2 个）…</translation>
    </message>
    <message>
        <source>Calibration pairs</source>
        <translation>标定数据对</translation>
    </message>
    <message>
        <source>Pairs CSV (*.csv);;All files (*)</source>
        <translation>数据对 CSV (*.csv);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Choose a pairs CSV first.</source>
        <translation>请先选择数据对 CSV 文件。</translation>
    </message>
    <message>
        <source>Not loaded: %1</source>
        <translation>未载入：%1</translation>
    </message>
    <message>
        <source>Starting the simulator…</source>
        <translation>正在启动仿真器…</translation>
    </message>
    <message>
        <source>Cancelling…</source>
        <translation>正在取消…</translation>
    </message>
    <message>
        <source>Collection cancelled: nothing was fitted.</source>
        <translation>采集已取消：未进行拟合。</translation>
    </message>
    <message>
        <source>The collection failed: %1</source>
        <translation>采集失败：%1</translation>
    </message>
    <message>
        <source>the simulated arm</source>
        <translation>仿真机械臂</translation>
    </message>
    <message>
        <source>Collected on the simulator: %1 poses, %2 s simulated in %3 s.</source>
        <translation>已在仿真器上采集：%1 个位姿，仿真 %2 s，用时 %3 s。</translation>
    </message>
    <message>
        <source>Fitted %1 sensors from %2.</source>
        <translation>已根据 %2 拟合 %1 个传感器。</translation>
    </message>
    <message>
        <source>joint %1 beta</source>
        <translation>关节 %1 β</translation>
    </message>
    <message>
        <source>joint %1 alpha</source>
        <translation>关节 %1 α</translation>
    </message>
    <message>
        <source>usable</source>
        <translation>可用</translation>
    </message>
    <message>
        <source>poor, accepted</source>
        <translation>较差，已接受</translation>
    </message>
    <message>
        <source>POOR</source>
        <translation>较差</translation>
    </message>
    <message>
        <source>refused</source>
        <translation>已拒绝</translation>
    </message>
    <message>
        <source>%1 — %2</source>
        <translation>%1 — %2</translation>
    </message>
    <message>
        <source>%1 sensors from %2: %3 usable, %4 poor (%5 accepted), %6 refused. Poor: residual RMS above %7° or more than %8 % of the points rejected.</source>
        <translation>%1 个传感器（来自 %2）：%3 个可用，%4 个较差（已接受 %5 个），%6 个被拒绝。较差：残差 RMS 超过 %7°，或被剔除的点超过 %8 %。</translation>
    </message>
    <message>
        <source>%1: residual of the fit</source>
        <translation>%1：拟合残差</translation>
    </message>
    <message>
        <source>%1 ± %2 counts/°</source>
        <translation>%1 ± %2 计数/°</translation>
    </message>
    <message>
        <source>%1 ± %2 counts</source>
        <translation>%1 ± %2 计数</translation>
    </message>
    <message>
        <source>%1 counts (%2°)</source>
        <translation>%1 计数（%2°）</translation>
    </message>
    <message>
        <source>%1°</source>
        <translation>%1°</translation>
    </message>
    <message>
        <source>%1° per count</source>
        <translation>每计数 %1°</translation>
    </message>
    <message>
        <source>%1° to %2°</source>
        <translation>%1° 至 %2°</translation>
    </message>
    <message>
        <source>— (refused)</source>
        <translation>—（已拒绝）</translation>
    </message>
    <message>
        <source>%1 used of %2 given, %3 rejected</source>
        <translation>共 %2 个点，使用 %1 个，剔除 %3 个</translation>
    </message>
    <message>
        <source>Flagged poor, not used unless you accept it: %1</source>
        <translation>标记为较差，除非您接受，否则不使用：%1</translation>
    </message>
    <message>
        <source>Refused, no mapping: %1</source>
        <translation>已拒绝，无映射：%1</translation>
    </message>
    <message>
        <source>Usable: within the thresholds.</source>
        <translation>可用：在阈值范围内。</translation>
    </message>
    <message>
        <source>%1: residual of the fit (%2 rejected points off the scale, up to %3°)</source>
        <translation>%1：拟合残差（%2 个剔除点超出刻度范围，最大 %3°）</translation>
    </message>
    <message>
        <source>No calibration yet: collect or load the pairs first.</source>
        <translation>尚无标定结果：请先采集或载入数据对。</translation>
    </message>
    <message>
        <source>%1 is refused: %2</source>
        <translation>%1 被拒绝：%2</translation>
    </message>
    <message>
        <source>%1 is flagged poor and not accepted: look at its residuals and tick &quot;Accept this poor fit&quot;, or collect its pairs again.</source>
        <translation>%1 被标记为较差且未被接受：请查看其残差并勾选“接受此较差拟合”，或重新采集其数据对。</translation>
    </message>
    <message>
        <source>Nothing can be saved (the file needs a usable mapping for every sensor):
%1</source>
        <translation>无法保存（标定文件要求每个传感器都有可用的映射）：
%1</translation>
    </message>
    <message>
        <source>Calibration file</source>
        <translation>标定文件</translation>
    </message>
    <message>
        <source>Calibration file (*.json);;All files (*)</source>
        <translation>标定文件 (*.json);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Choose where to save the calibration file.</source>
        <translation>请选择标定文件的保存位置。</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>未保存：%1</translation>
    </message>
    <message>
        <source>Wrote %1.</source>
        <translation>已写入 %1。</translation>
    </message>
    <message>
        <source>All %1 sensors are usable.</source>
        <translation>全部 %1 个传感器均可用。</translation>
    </message>
    <message>
        <source>%1 sensors; poor fits accepted by you, recorded with &quot;accept_poor&quot;: %2.</source>
        <translation>%1 个传感器；您已接受的较差拟合（以 &quot;accept_poor&quot; 记录）：%2。</translation>
    </message>
    <message>
        <source>Calibrate sensors</source>
        <translation>传感器标定</translation>
    </message>
    <message>
        <source>1 of 3: the calibration pairs</source>
        <translation>第 1 步（共 3 步）：标定数据对</translation>
    </message>
    <message>
        <source>2 of 3: the sensors one by one</source>
        <translation>第 2 步（共 3 步）：逐个检查传感器</translation>
    </message>
    <message>
        <source>3 of 3: save the calibration file</source>
        <translation>第 3 步（共 3 步）：保存标定文件</translation>
    </message>
    <message>
        <source>Collect on the simulated arm: a second simulator of this arm file (same seed, so the same sensors as the console&apos;s) sweeps every axis over ±%1° in %2 poses, one joint at a time, and pairs the simulator&apos;s true angle with the raw ADC count. The running arm is not moved. It takes 10–30 s, depending on the machine.</source>
        <translation>在仿真机械臂上采集：使用同一臂文件的第二个仿真器（相同种子，因此传感器与控制台的相同），逐个关节地在 %2 个位姿内将每个轴扫过 ±%1°，并将仿真器的真实角度与原始 ADC 计数配对。正在运行的机械臂不会移动。耗时 10–30 s，取决于机器。</translation>
    </message>
    <message>
        <source>Collect on the simulated arm: not available, the console runs a CAN arm. Record the pairs against a reference and load them as a CSV.</source>
        <translation>在仿真机械臂上采集：不可用，控制台正在运行 CAN 机械臂。请对照基准记录数据对，并以 CSV 载入。</translation>
    </message>
    <message>
        <source>Collect</source>
        <translation>采集</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>取消</translation>
    </message>
    <message>
        <source>Or load recorded pairs: a CSV with the header joint,axis,reference_deg,counts and one pair a line (joint 1-based, alpha or beta, degrees, ADC counts).</source>
        <translation>或载入记录的数据对：CSV 文件，表头为 joint,axis,reference_deg,counts，每行一个数据对（关节从 1 开始编号，alpha 或 beta，角度单位为度，ADC 计数）。</translation>
    </message>
    <message>
        <source>pairs.csv</source>
        <translation>pairs.csv</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>浏览…</translation>
    </message>
    <message>
        <source>Load</source>
        <translation>载入</translation>
    </message>
    <message>
        <source>Flag a sensor poor above a residual RMS of</source>
        <translation>残差 RMS 超过此值时将传感器标记为较差：</translation>
    </message>
    <message>
        <source> °</source>
        <translation> °</translation>
    </message>
    <message>
        <source>Gain</source>
        <translation>增益</translation>
    </message>
    <message>
        <source>Offset</source>
        <translation>偏置</translation>
    </message>
    <message>
        <source>Residual RMS</source>
        <translation>残差 RMS</translation>
    </message>
    <message>
        <source>Largest error</source>
        <translation>最大误差</translation>
    </message>
    <message>
        <source>Resolution</source>
        <translation>分辨率</translation>
    </message>
    <message>
        <source>Span</source>
        <translation>跨度</translation>
    </message>
    <message>
        <source>Points</source>
        <translation>点数</translation>
    </message>
    <message>
        <source>Accept this poor fit</source>
        <translation>接受此较差拟合</translation>
    </message>
    <message>
        <source>Scale the plot to the rejected points too</source>
        <translation>坐标范围也包含剔除点</translation>
    </message>
    <message>
        <source>points used</source>
        <translation>使用的点</translation>
    </message>
    <message>
        <source>rejected points</source>
        <translation>剔除的点</translation>
    </message>
    <message>
        <source>reference angle (°)</source>
        <translation>基准角度 (°)</translation>
    </message>
    <message>
        <source>residual (°)</source>
        <translation>残差 (°)</translation>
    </message>
    <message>
        <source>Rejected points</source>
        <translation>剔除的点</translation>
    </message>
    <message>
        <source>Point</source>
        <translation>点</translation>
    </message>
    <message>
        <source>Reference (°)</source>
        <translation>基准 (°)</translation>
    </message>
    <message>
        <source>Counts</source>
        <translation>计数</translation>
    </message>
    <message>
        <source>Residual (counts)</source>
        <translation>残差（计数）</translation>
    </message>
    <message>
        <source>Reason</source>
        <translation>原因</translation>
    </message>
    <message>
        <source>File</source>
        <translation>文件</translation>
    </message>
    <message>
        <source>Save</source>
        <translation>保存</translation>
    </message>
    <message>
        <source>The console does not change the sensor mappings of the arm it runs (the session keeps the arm file&apos;s model for its whole run), so this calibration is not applied now. To use it, set &quot;sensors&quot;: {&quot;calibration_file&quot;: &quot;%1&quot;} in the arm file %2 and restart the console.</source>
        <translation>控制台不会更改正在运行的机械臂的传感器映射（会话在整个运行期间保持臂文件的模型），因此此标定现在不会生效。要使用它，请在臂文件 %2 中设置 &quot;sensors&quot;: {&quot;calibration_file&quot;: &quot;%1&quot;}，然后重新启动控制台。</translation>
    </message>
    <message>
        <source>CALIBRATION.json</source>
        <translation>CALIBRATION.json</translation>
    </message>
    <message>
        <source>&lt; Back</source>
        <translation>&lt; 上一步</translation>
    </message>
    <message>
        <source>Next &gt;</source>
        <translation>下一步 &gt;</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>关闭</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::CameraFeed</name>
    <message>
        <source>file %1</source>
        <translation>文件 %1</translation>
    </message>
    <message>
        <source>camera %1: %2</source>
        <translation>相机 %1：%2</translation>
    </message>
    <message>
        <source>--camera: &quot;%1&quot; is neither a file nor a camera here (cameras found: %2)</source>
        <translation>--camera：“%1”既不是文件也不是本机的相机（找到的相机：%2）</translation>
    </message>
    <message>
        <source>none</source>
        <translation>无</translation>
    </message>
    <message>
        <source>camera %1 (%2)</source>
        <translation>相机 %1（%2）</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::ConnectionDialog</name>
    <message>
        <source>Connect to a CAN arm</source>
        <translation>连接 CAN 机械臂</translation>
    </message>
    <message>
        <source>Plugin</source>
        <translation>插件</translation>
    </message>
    <message>
        <source>Interfaces</source>
        <translation>接口</translation>
    </message>
    <message>
        <source>Connect timeout</source>
        <translation>连接超时</translation>
    </message>
    <message>
        <source>socketcan (Linux SocketCAN: the real arm)</source>
        <translation>socketcan（Linux SocketCAN：真实机械臂）</translation>
    </message>
    <message>
        <source>virtualcan (Qt&apos;s virtual bus: cdhm-armsim)</source>
        <translation>virtualcan（Qt 虚拟总线：cdhm-armsim）</translation>
    </message>
    <message>
        <source>e.g. can0,can1,can2,can3</source>
        <translation>例如 can0,can1,can2,can3</translation>
    </message>
    <message>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <source>The arm file&apos;s buses %1 go on the interfaces in order; a shorter list takes them in blocks (can0,can1: buses 1–2 on can0, 3–4 on can1); bus=interface maps each one. virtualcan has only can0 and can1; start cdhm-armsim on the same interfaces first.</source>
        <translation>机械臂文件的总线 %1 按顺序分配到各接口；接口较少时按块分配（can0,can1：总线 1–2 在 can0 上，3–4 在 can1 上）；总线=接口 可逐一指定。virtualcan 只有 can0 和 can1；请先在相同接口上启动 cdhm-armsim。</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>连接</translation>
    </message>
    <message>
        <source>Simulated arm</source>
        <translation>仿真机械臂</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>关闭</translation>
    </message>
    <message>
        <source>No CAN plugin is available in this Qt installation.</source>
        <translation>此 Qt 安装中没有可用的 CAN 插件。</translation>
    </message>
    <message>
        <source>Enter the interfaces the arm&apos;s buses run on, e.g. %1.</source>
        <translation>请输入机械臂总线所用的接口，例如 %1。</translation>
    </message>
    <message>
        <source>An empty interface name in &quot;%1&quot;: separate the names by single commas.</source>
        <translation>“%1”中有空的接口名：请用单个逗号分隔各名称。</translation>
    </message>
    <message>
        <source>&quot;%1&quot; is not an interface name (it contains a space).</source>
        <translation>“%1”不是接口名（其中含有空格）。</translation>
    </message>
    <message>
        <source>Connecting to %1 (every node is reset and configured; this takes a few seconds)…</source>
        <translation>正在连接 %1（每个节点都将复位并配置，需要几秒钟）…</translation>
    </message>
    <message>
        <source>The console runs on the simulated arm.</source>
        <translation>控制台正运行在仿真机械臂上。</translation>
    </message>
    <message>
        <source>The console runs on the CAN arm on %1.</source>
        <translation>控制台正运行在 %1 上的 CAN 机械臂上。</translation>
    </message>
    <message>
        <source>CAN log</source>
        <translation>CAN 日志</translation>
    </message>
    <message>
        <source>none (a file here gets every frame, candump format)</source>
        <translation>无（填写文件则记录每一帧，candump 格式）</translation>
    </message>
    <message>
        <source>Feed</source>
        <translation>进给</translation>
    </message>
    <message>
        <source>Home the feed if it has not been homed since power-on (it retracts to its stop)</source>
        <translation>若进给机构上电后尚未回零，则先回零（它会退回到限位挡块）</translation>
    </message>
    <message>
        <source>The console runs on no arm: the CAN arm did not connect. Connect again, or choose the simulated arm.</source>
        <translation>控制台当前未连接任何机械臂：CAN 机械臂未能连接。请重新连接，或选择仿真机械臂。</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::ControllerPanel</name>
    <message>
        <source>Controller</source>
        <translation>控制器</translation>
    </message>
    <message>
        <source>k_θ (angle gain)</source>
        <translation>k_θ（角度增益）</translation>
    </message>
    <message>
        <source>k_ε (elongation gain)</source>
        <translation>k_ε（伸长增益）</translation>
    </message>
    <message>
        <source>Dead zone α</source>
        <translation>死区 α</translation>
    </message>
    <message>
        <source>Dead zone β</source>
        <translation>死区 β</translation>
    </message>
    <message>
        <source>ε_d (desired elongation)</source>
        <translation>ε_d（期望伸长量）</translation>
    </message>
    <message>
        <source>Cable speed limit</source>
        <translation>绳索速度限制</translation>
    </message>
    <message>
        <source>Control rate</source>
        <translation>控制频率</translation>
    </message>
    <message>
        <source> 1/s</source>
        <translation> 1/s</translation>
    </message>
    <message>
        <source> °</source>
        <translation> °</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source> mm/s</source>
        <translation> mm/s</translation>
    </message>
    <message>
        <source>%1 Hz (set at connection)</source>
        <translation>%1 Hz（连接时设定）</translation>
    </message>
    <message>
        <source>Apply</source>
        <translation>应用</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1：%2</translation>
    </message>
    <message>
        <source>Not applied: %1</source>
        <translation>未应用：%1</translation>
    </message>
    <message>
        <source>Applied: %1</source>
        <translation>已应用：%1</translation>
    </message>
    <message>
        <source>Puller–follower (the paper&apos;s law)</source>
        <translation>主从控制（论文的控制律）</translation>
    </message>
    <message>
        <source>Angle only (no elongation loop)</source>
        <translation>仅角度（无伸长环）</translation>
    </message>
    <message>
        <source>Puller–follower with feedforward (default)</source>
        <translation>带前馈的主从控制（默认）</translation>
    </message>
    <message>
        <source>%1: %2 refused, the range is %3</source>
        <translation>%1：%2 被拒绝，范围为 %3</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::JointTargetPanel</name>
    <message>
        <source>Joint</source>
        <translation>关节</translation>
    </message>
    <message>
        <source>J%1</source>
        <translation>J%1</translation>
    </message>
    <message>
        <source> °</source>
        <translation> °</translation>
    </message>
    <message>
        <source>Apply</source>
        <translation>应用</translation>
    </message>
    <message>
        <source>Zero all</source>
        <translation>全部归零</translation>
    </message>
    <message>
        <source>Hold current</source>
        <translation>保持当前位置</translation>
    </message>
    <message>
        <source>Run preset</source>
        <translation>运行预设</translation>
    </message>
    <message>
        <source>α</source>
        <translation>α</translation>
    </message>
    <message>
        <source>β</source>
        <translation>β</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>阶跃</translation>
    </message>
    <message>
        <source>Sine</source>
        <translation>正弦</translation>
    </message>
    <message>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <source>Start generator</source>
        <translation>启动信号发生器</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>停止</translation>
    </message>
    <message>
        <source>Presets and generator</source>
        <translation>预设与信号发生器</translation>
    </message>
    <message>
        <source>%1 done</source>
        <translation>%1 已完成</translation>
    </message>
    <message>
        <source>%1: %2 refused, the range is %3</source>
        <translation>%1：%2 被拒绝，范围为 %3</translation>
    </message>
    <message>
        <source>α (deg, ±%1)</source>
        <translation>α（度，±%1）</translation>
    </message>
    <message>
        <source>β (deg, ±%1)</source>
        <translation>β（度，±%1）</translation>
    </message>
    <message>
        <source>Target of %1 (soft limit ±%2°)</source>
        <translation>%1 的目标（软限位 ±%2°）</translation>
    </message>
    <message>
        <source>Send the edited targets (marked) to the arm</source>
        <translation>将编辑过的目标（已标记）发送给机械臂</translation>
    </message>
    <message>
        <source>Fill every editor with 0°; Apply sends them</source>
        <translation>所有输入框填入 0°；点击“应用”发送</translation>
    </message>
    <message>
        <source>Make the measured pose the targets, at once</source>
        <translation>立即以测量姿态作为目标</translation>
    </message>
    <message>
        <source>Generator amplitude</source>
        <translation>发生器幅值</translation>
    </message>
    <message>
        <source>Generator period (sine)</source>
        <translation>发生器周期（正弦）</translation>
    </message>
    <message>
        <source>Stop the running preset or generator; the arm keeps its present targets</source>
        <translation>停止正在运行的预设或发生器；机械臂保持当前目标</translation>
    </message>
    <message>
        <source>Acknowledge the stop first</source>
        <translation>请先确认停止</translation>
    </message>
    <message>
        <source>J%1 %2</source>
        <translation>J%1 %2</translation>
    </message>
    <message>
        <source>%1 %2° → %3°</source>
        <translation>%1 %2° → %3°</translation>
    </message>
    <message>
        <source>Targets applied (unchanged)</source>
        <translation>已应用目标（未改变）</translation>
    </message>
    <message>
        <source>Targets applied: %1</source>
        <translation>已应用目标：%1</translation>
    </message>
    <message>
        <source>Zero filled in: Apply sends it</source>
        <translation>已填入零：点击“应用”发送</translation>
    </message>
    <message>
        <source>Running: %1, %2 of %3 s</source>
        <translation>运行中：%1，%2 / %3 s</translation>
    </message>
    <message>
        <source>Running: %1, %2 s (until stopped)</source>
        <translation>运行中：%1，%2 s（直到停止）</translation>
    </message>
    <message>
        <source>%1 stopped at %2 s: %3</source>
        <translation>%1 在 %2 s 时停止：%3</translation>
    </message>
    <message>
        <source>%1 refused: %2</source>
        <translation>%1 被拒绝：%2</translation>
    </message>
    <message numerus="yes">
        <source>%n target(s) edited, not applied (bold)</source>
        <translation>
            <numerusform>%n 个目标已编辑但未应用（粗体）</numerusform>
        </translation>
    </message>
    <message>
        <source>Generator refused: %1</source>
        <translation>发生器被拒绝：%1</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::LiveChartWidget</name>
    <message>
        <source>Export the visible range</source>
        <translation>导出可见范围</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV（*.csv）</translation>
    </message>
    <message>
        <source>Export the chart</source>
        <translation>导出图表</translation>
    </message>
    <message>
        <source>PNG (*.png)</source>
        <translation>PNG（*.png）</translation>
    </message>
    <message>
        <source>t (s, relative to now)</source>
        <translation>t（s，相对当前时刻）</translation>
    </message>
    <message>
        <source>Angles (deg)</source>
        <translation>角度（度）</translation>
    </message>
    <message>
        <source>Elongations (mm)</source>
        <translation>伸长量（mm）</translation>
    </message>
    <message>
        <source>Tip position (mm)</source>
        <translation>末端位置（mm）</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>暂停</translation>
    </message>
    <message>
        <source>Export CSV…</source>
        <translation>导出 CSV…</translation>
    </message>
    <message>
        <source>Export PNG…</source>
        <translation>导出 PNG…</translation>
    </message>
    <message>
        <source>α%1 desired</source>
        <translation>α%1 期望值</translation>
    </message>
    <message>
        <source>α%1</source>
        <translation>α%1</translation>
    </message>
    <message>
        <source>β%1 desired</source>
        <translation>β%1 期望值</translation>
    </message>
    <message>
        <source>β%1</source>
        <translation>β%1</translation>
    </message>
    <message>
        <source>angle (deg)</source>
        <translation>角度（度）</translation>
    </message>
    <message>
        <source>ε cable %1</source>
        <translation>绳索 %1 的 ε</translation>
    </message>
    <message>
        <source>elongation (mm)</source>
        <translation>伸长量（mm）</translation>
    </message>
    <message>
        <source>tip x</source>
        <translation>末端 x</translation>
    </message>
    <message>
        <source>tip y</source>
        <translation>末端 y</translation>
    </message>
    <message>
        <source>tip z</source>
        <translation>末端 z</translation>
    </message>
    <message>
        <source>tip (mm)</source>
        <translation>末端（mm）</translation>
    </message>
    <message>
        <source>Click: cursor A, Shift+click: cursor B</source>
        <translation>单击：光标 A，Shift+单击：光标 B</translation>
    </message>
    <message>
        <source>A: t %1 s, %2</source>
        <translation>A：t %1 s，%2</translation>
    </message>
    <message>
        <source>A: %1 s  B: %2 s  Δt %3 s  Δ %4 (%5)</source>
        <translation>A：%1 s  B：%2 s  Δt %3 s  Δ %4（%5）</translation>
    </message>
    <message>
        <source>%1: cannot be written: %2</source>
        <translation>%1：无法写入：%2</translation>
    </message>
    <message>
        <source>%1: cannot be written</source>
        <translation>%1：无法写入</translation>
    </message>
    <message>
        <source>t (s, recording time)</source>
        <translation>t（s，记录时间）</translation>
    </message>
    <message>
        <source>Joint %1</source>
        <translation>关节 %1</translation>
    </message>
    <message>
        <source>The joint the chart shows (also: click it in the 3D view)</source>
        <translation>曲线显示的关节（也可在三维视图中点击）</translation>
    </message>
    <message>
        <source>No live data since t = %1 s (%2 s ago): %3</source>
        <translation>自 t = %1 s 起无实时数据（%2 s 前）：%3</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::ObserverIndicator</name>
    <message>
        <source>Observer: waiting for the initial status</source>
        <translation>观测器：等待初始状态</translation>
    </message>
    <message>
        <source>unexpected contact, link %1, %2 N</source>
        <translation>意外接触，连杆 %1，%2 N</translation>
    </message>
    <message>
        <source>cable %1 broke</source>
        <translation>绳索 %1 断裂</translation>
    </message>
    <message>
        <source>cable %1 slipped %2 mm</source>
        <translation>绳索 %1 滑移 %2 mm</translation>
    </message>
    <message>
        <source>cable %1 at %2 N</source>
        <translation>绳索 %1 达到 %2 N</translation>
    </message>
    <message>
        <source>held at t = %1 s: %2</source>
        <translation>于 t = %1 s 保持：%2</translation>
    </message>
    <message>
        <source>Estimated tensions: least cable %1 %2 N, most cable %3 %4 N</source>
        <translation>估计张力：最小 绳索 %1 %2 N，最大 绳索 %3 %4 N</translation>
    </message>
    <message>
        <source>Last event: %1</source>
        <translation>最近事件：%1</translation>
    </message>
    <message>
        <source>Observer: %1</source>
        <translation>观测器：%1</translation>
    </message>
    <message>
        <source>Contact (expected): link %1, %2 N</source>
        <translation>接触（预期）：连杆 %1，%2 N</translation>
    </message>
    <message>
        <source>Contact: link %1, %2 N</source>
        <translation>接触：连杆 %1，%2 N</translation>
    </message>
    <message>
        <source>Observer: nothing unexplained</source>
        <translation>观测器：无未解释项</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::OperationPanel</name>
    <message>
        <source>Pretension</source>
        <translation>预紧</translation>
    </message>
    <message>
        <source>Enable without pretension</source>
        <translation>不预紧直接使能</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>Hold</source>
        <translation>保持</translation>
    </message>
    <message>
        <source>Acknowledge</source>
        <translation>确认</translation>
    </message>
    <message>
        <source>E-STOP  (Esc)</source>
        <translation>急停  (Esc)</translation>
    </message>
    <message>
        <source>State: %1</source>
        <translation>状态：%1</translation>
    </message>
    <message>
        <source>node %1 </source>
        <translation>节点 %1 </translation>
    </message>
    <message>
        <source>on bus %1 </source>
        <translation>总线 %1 上 </translation>
    </message>
    <message>
        <source>FAULT %1— %2. Every motor is held; acknowledge to continue.</source>
        <translation>故障 %1— %2。所有电机保持不动；确认后方可继续。</translation>
    </message>
    <message>
        <source>E-STOP — every motor is held; acknowledge to continue.</source>
        <translation>急停 — 所有电机保持不动；确认后方可继续。</translation>
    </message>
    <message>
        <source>This arm reports no cable tension (its arm file has no motors.current, so the drives&apos; currents say nothing of the cables): pretension it beforehand, then use Enable without pretension.</source>
        <translation>该机械臂不报告绳索张力（其机械臂文件没有 motors.current，驱动器的电流无法反映绳索受力）：请事先完成预紧，然后使用“不预紧直接使能”。</translation>
    </message>
    <message>
        <source>This fault needs the arm connected anew: Arm → Connect to CAN arm…</source>
        <translation>此故障需要重新连接机械臂：机械臂 → 连接 CAN 机械臂…</translation>
    </message>
    <message>
        <source>FAULT %1— %2. Every motor is held. Reconnect the arm to continue (Arm → Connect to CAN arm…): acknowledging cannot clear this fault.</source>
        <translation>故障 %1— %2。所有电机保持。请重新连接机械臂以继续（机械臂 → 连接 CAN 机械臂…）：确认无法清除此故障。</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::ReplayBar</name>
    <message>
        <source>%1×</source>
        <translation>%1×</translation>
    </message>
    <message>
        <source>%1 s / %2 s — %3</source>
        <translation>%1 秒 / %2 秒 — %3</translation>
    </message>
    <message>
        <source>Replay: %1</source>
        <translation>回放：%1</translation>
    </message>
    <message>
        <source>The 3D view, the cable gauges and the charts show the recording; the other panels still act on the live arm.</source>
        <translation>三维视图、绳索仪表和曲线图显示的是记录；其他面板仍然作用于实时机械臂。</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>暂停</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>播放</translation>
    </message>
    <message>
        <source>Drag to scrub through the recording</source>
        <translation>拖动以在记录中定位</translation>
    </message>
    <message>
        <source>Playback speed</source>
        <translation>回放速度</translation>
    </message>
    <message>
        <source>Back to live arm</source>
        <translation>返回实时机械臂</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::SensorConsistencyWidget</name>
    <message>
        <source>Each sensor against the angle the motors imply (cable lengths and modelled stretch); residual = measured − implied, mean over 0.5 s. Judged under puller-follower-ff only.</source>
        <translation>每个传感器与电机推算角度（由缆绳长度和建模伸长得出）的比较；残差 = 测量值 − 推算值，0.5 s 平均。仅在带前馈的主从控制律下判定。</translation>
    </message>
    <message>
        <source>Sensor</source>
        <translation>传感器</translation>
    </message>
    <message>
        <source>Measured (°)</source>
        <translation>测量值 (°)</translation>
    </message>
    <message>
        <source>Implied (°)</source>
        <translation>推算值 (°)</translation>
    </message>
    <message>
        <source>Residual (°)</source>
        <translation>残差 (°)</translation>
    </message>
    <message>
        <source>Status</source>
        <translation>状态</translation>
    </message>
    <message>
        <source>ok</source>
        <translation>正常</translation>
    </message>
    <message>
        <source>drift</source>
        <translation>漂移</translation>
    </message>
    <message>
        <source>stuck</source>
        <translation>卡滞</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::SteeringKeys</name>
    <message>
        <source>no key</source>
        <translation>没有按键</translation>
    </message>
    <message>
        <source>Esc is E-STOP</source>
        <translation>Esc 为急停</translation>
    </message>
    <message>
        <source>a modifier key cannot steer</source>
        <translation>修饰键不能用于操控</translation>
    </message>
    <message>
        <source>the arrow keys are the second keys of feeding and turning</source>
        <translation>方向键已是进给和转向的第二按键</translation>
    </message>
    <message>
        <source>%1 is already the key of another action</source>
        <translation>%1 已是另一个动作的按键</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::SteeringPanel</name>
    <message>
        <source>Steering: off</source>
        <translation>实时操控：关闭</translation>
    </message>
    <message>
        <source>Steering: keyboard, dead-man HELD</source>
        <translation>实时操控：键盘，使能键已按住</translation>
    </message>
    <message>
        <source>Off: Begin to steer from the present shape</source>
        <translation>关闭：点击“开始操控”从当前形状开始</translation>
    </message>
    <message>
        <source>Off: the arm is not running</source>
        <translation>关闭：机械臂未运行</translation>
    </message>
    <message>
        <source>Steering: stopped %1 by a limit</source>
        <translation>实时操控：%1时被限位停止</translation>
    </message>
    <message>
        <source>feeding in</source>
        <translation>进给</translation>
    </message>
    <message>
        <source>feeding back</source>
        <translation>回退</translation>
    </message>
    <message>
        <source>Steering (follow the leader)</source>
        <translation>实时操控（跟随引导路径）</translation>
    </message>
    <message>
        <source>Feed %1 mm at %2 mm/s</source>
        <translation>进给 %1 mm，速度 %2 mm/s</translation>
    </message>
    <message>
        <source>Curvature: yaw %1 °/m, pitch %2 °/m%3</source>
        <translation>曲率：偏航 %1 °/m，俯仰 %2 °/m%3</translation>
    </message>
    <message>
        <source> (clamped to %1 °/m)</source>
        <translation>（已限制为 %1 °/m）</translation>
    </message>
    <message numerus="yes">
        <source>Clamped %n time(s), stopped %1 time(s)</source>
        <translation>
            <numerusform>已限制 %n 次，已停止 %1 次</numerusform>
        </translation>
    </message>
    <message>
        <source>Leader %1 m (grown %2 m)</source>
        <translation>引导路径 %1 m（新增 %2 m）</translation>
    </message>
    <message>
        <source>%1 of %2 mm</source>
        <translation>%1 / %2 mm</translation>
    </message>
    <message>
        <source>cable %1: %2 of %3 mm</source>
        <translation>绳索 %1：%2 / %3 mm</translation>
    </message>
    <message>
        <source>Last stop: %1</source>
        <translation>上次停止：%1</translation>
    </message>
    <message>
        <source>Begin steering</source>
        <translation>开始操控</translation>
    </message>
    <message>
        <source>Steer live from the arm&apos;s present shape: the body follows the tip&apos;s path (the leader)</source>
        <translation>从机械臂当前形状开始实时操控：臂体沿末端走过的路径（引导路径）跟随</translation>
    </message>
    <message>
        <source>End</source>
        <translation>结束</translation>
    </message>
    <message>
        <source>Release the feed, end steering once it is at rest; the arm holds its shape</source>
        <translation>松开进给，静止后结束操控；机械臂保持其形状</translation>
    </message>
    <message>
        <source>Steer with the keyboard</source>
        <translation>用键盘操控</translation>
    </message>
    <message>
        <source>Feed speed</source>
        <translation>进给速度</translation>
    </message>
    <message>
        <source>How fast W and S feed the arm in and back</source>
        <translation>W 和 S 送入和回退机械臂的速度</translation>
    </message>
    <message>
        <source>Curvature</source>
        <translation>曲率</translation>
    </message>
    <message>
        <source>How sharply A, D, R and F turn the tip, per metre of feed</source>
        <translation>A、D、R、F 使末端转向的程度（每米进给）</translation>
    </message>
    <message>
        <source>Feed in its stroke</source>
        <translation>进给行程</translation>
    </message>
    <message>
        <source>Cable travel (nearest its limit)</source>
        <translation>绳索行程（最接近限位者）</translation>
    </message>
    <message>
        <source>Gamepad connected: %1</source>
        <translation>手柄已连接：%1</translation>
    </message>
    <message>
        <source>Gamepad disconnected%1</source>
        <translation>手柄已断开%1</translation>
    </message>
    <message>
        <source>: steering released, the feed stops</source>
        <translation>：实时操控已松开，进给停止</translation>
    </message>
    <message>
        <source>Steering feed speed: %1 refused, the range is %2</source>
        <translation>实时操控进给速度：%1 被拒绝，范围为 %2</translation>
    </message>
    <message>
        <source>Steering curvature: %1 refused, the range is %2 (what the joints can follow)</source>
        <translation>实时操控曲率：%1 被拒绝，范围为 %2（关节可跟随的范围）</translation>
    </message>
    <message>
        <source>gamepad %1</source>
        <translation>手柄 %1</translation>
    </message>
    <message>
        <source>Steering: off (%1)</source>
        <translation>实时操控：关闭（%1）</translation>
    </message>
    <message>
        <source>Steering: %1, dead-man HELD</source>
        <translation>实时操控：%1，使能键已按住</translation>
    </message>
    <message>
        <source>Steering: no input (keyboard off, no gamepad)</source>
        <translation>实时操控：无输入（键盘已关闭，无手柄）</translation>
    </message>
    <message>
        <source>keyboard</source>
        <translation>键盘</translation>
    </message>
    <message>
        <source>keyboard or %1</source>
        <translation>键盘或%1</translation>
    </message>
    <message>
        <source>Steering: %1, dead-man released (hold Space or RB)</source>
        <translation>实时操控：%1，使能键已松开（按住空格或 RB）</translation>
    </message>
    <message>
        <source>Gamepad: hold RB (dead-man); right trigger feeds in, left trigger back; the left stick turns the tip; D-pad up and down: speed ±10 %. A gamepad that disconnects releases the feed.</source>
        <translation>手柄：按住 RB（使能键）；右扳机进给，左扳机回退；左摇杆使末端转向；十字键上下：速度 ±10 %。手柄断开时进给松开。</translation>
    </message>
    <message>
        <source>Jog speed</source>
        <translation>点动速度</translation>
    </message>
    <message>
        <source>%1: stopped by a limit</source>
        <translation>%1：被限位停止</translation>
    </message>
    <message>
        <source>Tip at (%1, %2, %3) mm, pointing %4° left, %5° up</source>
        <translation>末端位于 (%1, %2, %3) mm，指向左 %4°、上 %5°</translation>
    </message>
    <message>
        <source>Mode</source>
        <translation>模式</translation>
    </message>
    <message>
        <source>Follow the leader</source>
        <translation>跟随引导路径</translation>
    </message>
    <message>
        <source>Tip pointing</source>
        <translation>末端指向</translation>
    </message>
    <message>
        <source>Cartesian jog</source>
        <translation>笛卡尔点动</translation>
    </message>
    <message>
        <source>Follow the leader: the feed pushes the arm in and the body follows the tip&apos;s path. Tip pointing: the feed held, the distal joints turn the tip. Cartesian jog: the tip moved along x, y, z of the base frame by every joint and the feed. Changed at rest only.</source>
        <translation>跟随引导路径：进给将机械臂推入，臂体沿末端走过的路径跟随。末端指向：进给保持，远端关节转动末端。笛卡尔点动：所有关节和进给使末端沿基座坐标系的 x、y、z 移动。仅在静止时切换。</translation>
    </message>
    <message>
        <source>Turn rate</source>
        <translation>转向速率</translation>
    </message>
    <message>
        <source>How fast A, D, R and F turn the tip in pointing</source>
        <translation>末端指向模式下 A、D、R、F 转动末端的速度</translation>
    </message>
    <message>
        <source>Save the steered path</source>
        <translation>保存操控路径</translation>
    </message>
    <message>
        <source>Path files (*.json)</source>
        <translation>路径文件（*.json）</translation>
    </message>
    <message>
        <source>The steered path was not saved: %1</source>
        <translation>操控路径未保存：%1</translation>
    </message>
    <message>
        <source>Steered path saved to %1 (%2 waypoints)</source>
        <translation>操控路径已保存到 %1（%2 个路点）</translation>
    </message>
    <message>
        <source>Save steered path…</source>
        <translation>保存操控路径…</translation>
    </message>
    <message>
        <source>The leader steered so far as a path file (base frame), which a path section or the Trajectory panel traces again</source>
        <translation>将目前操控的引导路径保存为路径文件（基座坐标系），可由路径配置或轨迹面板再次跟踪</translation>
    </message>
    <message>
        <source>Repeat as a path</source>
        <translation>作为路径重复</translation>
    </message>
    <message>
        <source>Trace the steered path again as a planned path in the Trajectory panel (check, move to start, start; Reverse out retraces it)</source>
        <translation>在轨迹面板中将操控路径作为规划路径再次跟踪（检查、移到起点、开始；“反向退出”沿原路返回）</translation>
    </message>
    <message>
        <source>Steering keys not changed: %1</source>
        <translation>操控按键未更改：%1</translation>
    </message>
    <message>
        <source>Steering keys: dead-man %1, feed %2/%3, turn %4/%5, up/down %6/%7</source>
        <translation>操控按键：使能键 %1，进给 %2/%3，转向 %4/%5，上/下 %6/%7</translation>
    </message>
    <message>
        <source>Steering keys</source>
        <translation>操控按键</translation>
    </message>
    <message>
        <source>Dead-man (hold)</source>
        <translation>使能键（按住）</translation>
    </message>
    <message>
        <source>Feed in</source>
        <translation>进给</translation>
    </message>
    <message>
        <source>Feed back</source>
        <translation>回退</translation>
    </message>
    <message>
        <source>Turn left</source>
        <translation>左转</translation>
    </message>
    <message>
        <source>Turn right</source>
        <translation>右转</translation>
    </message>
    <message>
        <source>Turn up</source>
        <translation>上转</translation>
    </message>
    <message>
        <source>Turn down</source>
        <translation>下转</translation>
    </message>
    <message>
        <source>Faster</source>
        <translation>加速</translation>
    </message>
    <message>
        <source>Slower</source>
        <translation>减速</translation>
    </message>
    <message>
        <source>Hold %1 (dead-man) and: %2/↑ feed in, %3/↓ feed back, %4/← turn left, %5/→ turn right, %6 turn up, %7 turn down, %8 and %9 speed ±10 %. Letting the dead-man go brakes the feed to a stop. Esc is E-STOP.</source>
        <translation>按住 %1（使能键）并：%2/↑ 进给，%3/↓ 回退，%4/← 左转，%5/→ 右转，%6 上转，%7 下转，%8 和 %9 速度 ±10 %。松开使能键则进给制动停止。Esc 为急停。</translation>
    </message>
    <message>
        <source>Tip pointing: the turn keys (the stick) turn the tip at the turn rate. Cartesian jog: the feed keys (the triggers) move the tip along x, left and right along y, up and down along z (the stick) at the jog speed.</source>
        <translation>末端指向：转向键（摇杆）以转向速率转动末端。笛卡尔点动：进给键（扳机）沿 x、左右键沿 y、上下键沿 z（摇杆）以点动速度移动末端。</translation>
    </message>
    <message>
        <source>Keys…</source>
        <translation>按键…</translation>
    </message>
    <message>
        <source>Change the steering keys (kept in the settings)</source>
        <translation>更改操控按键（保存在设置中）</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::StepReadoutWidget</name>
    <message>
        <source>Joint</source>
        <translation>关节</translation>
    </message>
    <message>
        <source>Axis</source>
        <translation>轴</translation>
    </message>
    <message>
        <source>Target (°)</source>
        <translation>目标（°）</translation>
    </message>
    <message>
        <source>Settling (s)</source>
        <translation>调节时间（s）</translation>
    </message>
    <message>
        <source>Overshoot (°)</source>
        <translation>超调（°）</translation>
    </message>
    <message>
        <source>Steady error (°)</source>
        <translation>稳态误差（°）</translation>
    </message>
    <message>
        <source>β</source>
        <translation>β</translation>
    </message>
    <message>
        <source>α</source>
        <translation>α</translation>
    </message>
    <message>
        <source>not settled</source>
        <translation>未稳定</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::TipCameraWidget</name>
    <message>
        <source>Keep upright</source>
        <translation>保持正立</translation>
    </message>
    <message>
        <source>Undo the tip&apos;s roll so that up in the image is up in the world</source>
        <translation>抵消尖端的滚转，使图像的上方即世界的上方</translation>
    </message>
    <message>
        <source>Simulated camera (rendered from the tip)</source>
        <translation>仿真相机（从尖端渲染）</translation>
    </message>
    <message>
        <source>Feed %1 mm</source>
        <translation>进给 %1 mm</translation>
    </message>
    <message>
        <source>Heading %1° yaw, %2° pitch</source>
        <translation>朝向：偏航 %1°，俯仰 %2°</translation>
    </message>
    <message>
        <source>Roll %1° undone</source>
        <translation>滚转 %1° 已抵消</translation>
    </message>
    <message>
        <source>Looking vertically: the roll cannot be undone</source>
        <translation>竖直观察：无法抵消滚转</translation>
    </message>
    <message>
        <source>Roll %1° (the image rolls with the tip)</source>
        <translation>滚转 %1°（图像随尖端滚转）</translation>
    </message>
    <message>
        <source>Waiting for %1…</source>
        <translation>正在等待 %1…</translation>
    </message>
    <message>
        <source>No environment: the simulated camera has nothing to see (cdhm-console --environment FILE, or --camera SOURCE for a real one)</source>
        <translation>没有环境：仿真相机无物可见（cdhm-console --environment FILE，或用 --camera SOURCE 接真实相机）</translation>
    </message>
    <message>
        <source>No image yet</source>
        <translation>尚无图像</translation>
    </message>
    <message>
        <source>%1/camera: cannot be created</source>
        <translation>%1/camera：无法创建</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1：%2</translation>
    </message>
    <message numerus="yes">
        <source>REPLAY: the recording&apos;s %n snapshot(s)</source>
        <translation>
            <numerusform>回放：记录中的 %n 张快照</numerusform>
        </translation>
    </message>
    <message>
        <source>No snapshot yet at this time of the recording</source>
        <translation>记录的此时刻尚无快照</translation>
    </message>
</context>
<context>
    <name>cdhm::widgets::TrajectoryPanel</name>
    <message>
        <source>Load path</source>
        <translation>加载路径</translation>
    </message>
    <message>
        <source>Save path</source>
        <translation>保存路径</translation>
    </message>
    <message>
        <source>Path</source>
        <translation>路径</translation>
    </message>
    <message>
        <source>Feed and trace</source>
        <translation>进给与跟踪</translation>
    </message>
    <message>
        <source>Preset</source>
        <translation>预设</translation>
    </message>
    <message>
        <source>x (mm)</source>
        <translation>x（mm）</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y（mm）</translation>
    </message>
    <message>
        <source>z (mm)</source>
        <translation>z（mm）</translation>
    </message>
    <message>
        <source>marker</source>
        <translation>标记</translation>
    </message>
    <message>
        <source>Waypoints in millimetres from the arm&apos;s tip at feed 0 (x along the feed, y left, z up)</source>
        <translation>路径点，以进给为 0 时机械臂末端为原点，单位毫米（x 沿进给方向，y 向左，z 向上）</translation>
    </message>
    <message>
        <source>Add waypoint</source>
        <translation>添加路径点</translation>
    </message>
    <message>
        <source>Remove waypoint</source>
        <translation>删除路径点</translation>
    </message>
    <message>
        <source>Check path</source>
        <translation>检查路径</translation>
    </message>
    <message>
        <source>Preview</source>
        <translation>预览</translation>
    </message>
    <message>
        <source>The planned arm along the path, from the first feed to the last</source>
        <translation>沿路径规划的机械臂形状，从起始进给到最终进给</translation>
    </message>
    <message>
        <source>Feed speed</source>
        <translation>进给速度</translation>
    </message>
    <message>
        <source>Move to start</source>
        <translation>移动到起点</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>Resume</source>
        <translation>继续</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>暂停</translation>
    </message>
    <message>
        <source>Reverse out</source>
        <translation>沿原路退出</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>停止</translation>
    </message>
    <message>
        <source>%p %</source>
        <translation>%p %</translation>
    </message>
    <message>
        <source>No path checked yet.</source>
        <translation>尚未检查路径。</translation>
    </message>
    <message>
        <source>Cannot load %1: %2</source>
        <translation>无法加载 %1：%2</translation>
    </message>
    <message>
        <source>Cannot save %1: %2</source>
        <translation>无法保存 %1：%2</translation>
    </message>
    <message>
        <source>Saved %1.</source>
        <translation>已保存 %1。</translation>
    </message>
    <message>
        <source>Waypoint %1, %2: &quot;%3&quot; is not a number of millimetres</source>
        <translation>路径点 %1，%2：“%3”不是以毫米为单位的数字</translation>
    </message>
    <message>
        <source>Path of %1 mm checked: the tip traces it over %2 mm of feed.</source>
        <translation>已检查长度 %1 mm 的路径：末端在 %2 mm 的进给内完成跟踪。</translation>
    </message>
    <message>
        <source>Warning: %1</source>
        <translation>警告：%1</translation>
    </message>
    <message>
        <source>Refused: %1</source>
        <translation>已拒绝：%1</translation>
    </message>
    <message>
        <source>Feed %1 mm: tip at %2 mm along the path</source>
        <translation>进给 %1 mm：末端位于路径上 %2 mm 处</translation>
    </message>
    <message>
        <source>Tip at %1 mm along the path, feed %2 mm</source>
        <translation>末端位于路径上 %1 mm 处，进给 %2 mm</translation>
    </message>
    <message>
        <source>Deviation: tip %1 mm, worst joint centre %2 mm (joint %3)</source>
        <translation>偏差：末端 %1 mm，最大关节中心偏差 %2 mm（关节 %3）</translation>
    </message>
    <message>
        <source>Start refused: %1</source>
        <translation>启动被拒绝：%1</translation>
    </message>
    <message>
        <source>Feeding in.</source>
        <translation>正在进给。</translation>
    </message>
    <message>
        <source>Backing out along the path.</source>
        <translation>正在沿路径退出。</translation>
    </message>
    <message>
        <source>Paused.</source>
        <translation>已暂停。</translation>
    </message>
    <message>
        <source>At the end of the path.</source>
        <translation>已到达路径终点。</translation>
    </message>
    <message>
        <source>Back at the start.</source>
        <translation>已回到起点。</translation>
    </message>
    <message>
        <source>Stopped.</source>
        <translation>已停止。</translation>
    </message>
    <message>
        <source>Paths (*.json *.csv);;All files (*)</source>
        <translation>路径文件（*.json *.csv）;;所有文件（*）</translation>
    </message>
    <message>
        <source>Path JSON (*.json);;Path CSV (*.csv)</source>
        <translation>路径 JSON（*.json）;;路径 CSV（*.csv）</translation>
    </message>
    <message>
        <source>Load…</source>
        <translation>加载…</translation>
    </message>
    <message>
        <source>Save…</source>
        <translation>保存…</translation>
    </message>
    <message>
        <source>Paper-like curve</source>
        <translation>类论文曲线</translation>
    </message>
    <message>
        <source>Arc</source>
        <translation>圆弧</translation>
    </message>
    <message>
        <source>S-curve</source>
        <translation>S 形曲线</translation>
    </message>
    <message>
        <source>Helix</source>
        <translation>螺旋线</translation>
    </message>
    <message>
        <source>Straight</source>
        <translation>直线</translation>
    </message>
    <message>
        <source>Choose a preset…</source>
        <translation>选择预设…</translation>
    </message>
    <message>
        <source>A path needs at least 2 waypoints, the table has %1: choose a preset, load a file or add waypoints</source>
        <translation>路径至少需要 2 个路径点，表中只有 %1 个：请选择预设、加载文件或添加路径点</translation>
    </message>
    <message>
        <source>Feed speed: %1 refused, the range is %2</source>
        <translation>进给速度：%1 被拒绝，范围为 %2</translation>
    </message>
</context>
<context>
    <name>main</name>
    <message>
        <source>Operator console for the cable-driven snake arm.</source>
        <translation>绳驱蛇形机械臂的操作控制台。</translation>
    </message>
    <message>
        <source>Run on the embedded simulated arm (default).</source>
        <translation>在内置仿真机械臂上运行（默认）。</translation>
    </message>
    <message>
        <source>Arm file (default: the shipped SJTU arm).</source>
        <translation>机械臂文件（默认：随附的上海交大机械臂）。</translation>
    </message>
    <message>
        <source>Language: en or zh_CN (default: the system&apos;s, or the last chosen).</source>
        <translation>语言：en 或 zh_CN（默认：系统语言或上次选择的语言）。</translation>
    </message>
    <message>
        <source>Run the paper&apos;s experiments one after another with captions.</source>
        <translation>依次运行论文中的实验，并附说明文字。</translation>
    </message>
    <message>
        <source>Save the whole window to FILE after --after-s seconds and exit.</source>
        <translation>在 --after-s 秒后将整个窗口保存到 FILE 并退出。</translation>
    </message>
    <message>
        <source>Seconds to run before the screenshot (default 8).</source>
        <translation>截图前运行的秒数（默认 8）。</translation>
    </message>
    <message>
        <source>Record the session to DIR (telemetry, events, header).</source>
        <translation>将会话记录到 DIR（遥测、事件、文件头）。</translation>
    </message>
    <message>
        <source>With --can: seconds to wait for each interface (default 2).</source>
        <translation>与 --can 一起使用：等待每个接口的秒数（默认 2）。</translation>
    </message>
    <message>
        <source>Fill the screen with the window (under Xvfb, which has no window manager to maximise it).</source>
        <translation>窗口填满屏幕（在没有窗口管理器可最大化窗口的 Xvfb 下）。</translation>
    </message>
    <message>
        <source>Pretension (on CAN: enable) and start the arm at launch; then run --preset or trace --path.</source>
        <translation>启动时预紧（CAN 上：使能）并启动机械臂；然后运行 --preset 或跟踪 --path。</translation>
    </message>
    <message>
        <source>Preset to run once the arm runs (with --run or --screenshot): %1.</source>
        <translation>机械臂运行后要执行的预设（配合 --run 或 --screenshot）：%1。</translation>
    </message>
    <message>
        <source>With --can: write every CAN frame sent and received to FILE, in candump format.</source>
        <translation>与 --can 一起使用：将收发的每个 CAN 帧以 candump 格式写入 FILE。</translation>
    </message>
    <message>
        <source>With --can: home the feed at connect if it has not been homed since power-on (it retracts to its stop); without it such a connect is refused.</source>
        <translation>配合 --can：连接时若进给机构上电后尚未回零，则先回零（它会退回到限位挡块）；不加此选项时这样的连接会被拒绝。</translation>
    </message>
    <message>
        <source>The place the arm works in (docs/environments.md): drawn in the 3D view, clearance every cycle, the virtual fixture keeps the margin; the simulated arm touches its solids.</source>
        <translation>机械臂的工作环境（docs/environments.md）：在三维视图中绘制，每个周期计算间隙，虚拟夹具保持安全裕量；仿真机械臂会与其中的实体接触。</translation>
    </message>
    <message>
        <source>Path preset (%1) or path file (*.json, *.csv) to load in the trajectory panel; with --run or --screenshot it is traced once the arm runs.</source>
        <translation>要载入轨迹面板的路径预设（%1）或路径文件（*.json、*.csv）；配合 --run 或 --screenshot，机械臂运行后即跟踪该路径。</translation>
    </message>
    <message>
        <source>The tip camera&apos;s image from SOURCE instead of the simulated one: a camera (its id, e.g. /dev/video0, its name, or default) or a video file or stream URL (docs/tip-camera.md).</source>
        <translation>尖端相机图像取自 SOURCE 而非仿真：相机（其 id，如 /dev/video0，其名称，或 default）或视频文件、流 URL（docs/tip-camera.md）。</translation>
    </message>
    <message>
        <source>Serve the arm live and read-only over the Foxglove WebSocket protocol on PORT (loopback), or ADDR:PORT (* for every interface): docs/monitor.md. Needs --monitor-token-file.</source>
        <translation>通过 Foxglove WebSocket 协议在 PORT（本机回环）或 ADDR:PORT（* 表示所有接口）上实时、只读地提供机械臂数据：docs/monitor.md。需要 --monitor-token-file。</translation>
    </message>
    <message>
        <source>The token the monitor&apos;s clients give as ?token= (the file&apos;s first line, at least 8 characters).</source>
        <translation>监视器客户端以 ?token= 提供的令牌（文件的第一行，至少 8 个字符）。</translation>
    </message>
    <message>
        <source>With --monitor: TLS (wss://) with this PEM certificate (and --monitor-key).</source>
        <translation>与 --monitor 一起：使用此 PEM 证书（及 --monitor-key）启用 TLS（wss://）。</translation>
    </message>
    <message>
        <source>With --monitor: the certificate&apos;s PEM private key.</source>
        <translation>与 --monitor 一起：证书的 PEM 私钥。</translation>
    </message>
    <message>
        <source>With --monitor: at most N clients at once (default 20).</source>
        <translation>与 --monitor 一起：同时最多 N 个客户端（默认 20）。</translation>
    </message>
    <message>
        <source>Run on a CAN arm instead: socketcan (the arm file&apos;s interfaces), socketcan:can0,can1,..., or virtualcan:can0,can1 against cdhm-armsim. An arm that does not connect leaves the window open on no arm, with the reason (also on stderr) and the Connect dialog; with --screenshot the console exits with status 2 instead.</source>
        <translation>改为在 CAN 机械臂上运行：socketcan（机械臂文件中的接口）、socketcan:can0,can1,...，或 virtualcan:can0,can1（连接 cdhm-armsim）。机械臂未能连接时，窗口保持打开且不连接任何机械臂，并显示原因（同时输出到 stderr）和连接对话框；使用 --screenshot 时控制台则以退出状态 2 结束。</translation>
    </message>
    <message>
        <source>Solids in FILE (an environment file) that only the simulated arm touches: not drawn, not in the clearance, unknown to the observer, which must find them (docs/observer.md).</source>
        <translation>FILE（环境文件）中仅仿真机械臂会接触的物体：不绘制、不计入间隙、观测器也不知道，须由它自行发现（docs/observer.md）。</translation>
    </message>
</context>
</TS>

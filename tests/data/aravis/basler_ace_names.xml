<?xml version="1.0" encoding="utf-8"?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- A GenICam description for arv-fake-gv-camera-0.8 -g that names its features the way Basler
     ace GigE cameras do (ExposureTimeAbs, GainRaw, AcquisitionFrameRateAbs with
     AcquisitionFrameRateEnable, TriggerSource Line1, PixelFormat RGB8Packed) instead of the SFNC
     names (ExposureTime, Gain, AcquisitionFrameRate). Written for edgepose's tests from the GenApi
     schema; the register addresses are the fake device's register map (Aravis arvfakecamera.h):
     0x100 Width, 0x104 Height, 0x110 gain, 0x118/0x11c sensor size, 0x120 exposure (us),
     0x124 acquisition command, 0x128 pixel format, 0x12c acquisition mode, 0x130/0x134 offsets,
     0x138 frame period (us), 0x1f0 a spare test register (here: AcquisitionFrameRateEnable),
     0x300.. trigger mode/source/activation/software per selector. -->
<RegisterDescription ModelName="Fake" VendorName="Aravis" StandardNameSpace="None"
	SchemaMajorVersion="1" SchemaMinorVersion="0" SchemaSubMinorVersion="1"
	MajorVersion="1" MinorVersion="0" SubMinorVersion="0" ToolTip="Fake camera, Basler ace feature names"
	ProductGuid="0" VersionGuid="0" xmlns="http://www.genicam.org/GenApi/Version_1_0"
	xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
	xsi:schemaLocation="http://www.genicam.org/GenApi/Version_1_0 GenApiSchema.xsd">

	<Category Name="Root" NameSpace="Standard">
		<pFeature>DeviceVendorName</pFeature>
		<pFeature>DeviceModelName</pFeature>
		<pFeature>Width</pFeature>
		<pFeature>Height</pFeature>
		<pFeature>PixelFormat</pFeature>
		<pFeature>ExposureTimeAbs</pFeature>
		<pFeature>GainRaw</pFeature>
		<pFeature>AcquisitionFrameRateAbs</pFeature>
		<pFeature>AcquisitionFrameRateEnable</pFeature>
		<pFeature>TriggerMode</pFeature>
	</Category>

	<StringReg Name="DeviceVendorName" NameSpace="Standard">
		<Address>0x48</Address>
		<Length>32</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceModelName" NameSpace="Standard">
		<Address>0x68</Address>
		<Length>32</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceManufacturerInfo" NameSpace="Standard">
		<Address>0xa8</Address>
		<Length>48</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceID" NameSpace="Standard">
		<Address>0xd8</Address>
		<Length>16</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
	</StringReg>
	<StringReg Name="DeviceVersion" NameSpace="Standard">
		<Address>0x88</Address>
		<Length>32</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
	</StringReg>
	<Integer Name="SensorWidth" NameSpace="Standard">
		<pValue>SensorWidthRegister</pValue>
		<Min>1</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="SensorWidthRegister">
		<Address>0x11c</Address>
		<Length>4</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="SensorHeight" NameSpace="Standard">
		<pValue>SensorHeightRegister</pValue>
		<Min>1</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="SensorHeightRegister">
		<Address>0x118</Address>
		<Length>4</Length>
		<AccessMode>RO</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="OffsetX" NameSpace="Standard">
		<pValue>OffsetXRegister</pValue>
		<Min>0</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="OffsetXRegister">
		<Address>0x130</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="OffsetY" NameSpace="Standard">
		<pValue>OffsetYRegister</pValue>
		<Min>0</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="OffsetYRegister">
		<Address>0x134</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="Width" NameSpace="Standard">
		<pValue>WidthRegister</pValue>
		<Min>1</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="WidthRegister">
		<Address>0x100</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="Height" NameSpace="Standard">
		<pValue>HeightRegister</pValue>
		<Min>1</Min>
		<Max>65535</Max>
	</Integer>
	<IntReg Name="HeightRegister">
		<Address>0x104</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="BinningHorizontal" NameSpace="Standard">
		<pValue>BinningHorizontalRegister</pValue>
		<Min>1</Min>
		<Max>16</Max>
	</Integer>
	<IntReg Name="BinningHorizontalRegister">
		<Address>0x108</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="BinningVertical" NameSpace="Standard">
		<pValue>BinningVerticalRegister</pValue>
		<Min>1</Min>
		<Max>16</Max>
	</Integer>
	<IntReg Name="BinningVerticalRegister">
		<Address>0x10c</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="PixelFormat" NameSpace="Standard">
		<EnumEntry Name="Mono8" NameSpace="Standard">
			<Value>17301505</Value>
		</EnumEntry>
		<EnumEntry Name="Mono16" NameSpace="Standard">
			<Value>17825799</Value>
		</EnumEntry>
		<EnumEntry Name="BayerRG8" NameSpace="Standard">
			<Value>17301513</Value>
		</EnumEntry>
		<EnumEntry Name="BayerGB8" NameSpace="Standard">
			<Value>17301514</Value>
		</EnumEntry>
		<EnumEntry Name="RGB8Packed" NameSpace="Standard">
			<Value>35127316</Value>
		</EnumEntry>
		<pValue>PixelFormatRegister</pValue>
	</Enumeration>
	<IntReg Name="PixelFormatRegister">
		<Address>0x128</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Command Name="AcquisitionStart" NameSpace="Standard">
		<pValue>AcquisitionCommandRegister</pValue>
		<CommandValue>1</CommandValue>
	</Command>
	<Command Name="AcquisitionStop" NameSpace="Standard">
		<pValue>AcquisitionCommandRegister</pValue>
		<CommandValue>0</CommandValue>
	</Command>
	<IntReg Name="AcquisitionCommandRegister">
		<Address>0x124</Address>
		<Length>4</Length>
		<AccessMode>WO</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="AcquisitionMode" NameSpace="Standard">
		<EnumEntry Name="Continuous" NameSpace="Standard">
			<Value>1</Value>
		</EnumEntry>
		<EnumEntry Name="SingleFrame" NameSpace="Standard">
			<Value>2</Value>
		</EnumEntry>
		<EnumEntry Name="MultiFrame" NameSpace="Standard">
			<Value>3</Value>
		</EnumEntry>
		<pValue>AcquisitionModeRegister</pValue>
	</Enumeration>
	<IntReg Name="AcquisitionModeRegister">
		<Address>0x12c</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Float Name="AcquisitionFrameRateAbs" NameSpace="Standard">
		<pValue>AcquisitionFrameRateConverter</pValue>
		<Min>0.1</Min>
		<Max>1000.0</Max>
	</Float>
	<Converter Name="AcquisitionFrameRateConverter">
		<FormulaTo>(1000000 / FROM)</FormulaTo>
		<FormulaFrom>(1000000 / TO)</FormulaFrom>
		<pValue>AcquisitionFramePeriod</pValue>
	</Converter>
	<Integer Name="AcquisitionFramePeriod" NameSpace="Standard">
		<pValue>AcquisitionFramePeriodRegister</pValue>
		<Min>1000</Min>
		<Max>10000000</Max>
	</Integer>
	<IntReg Name="AcquisitionFramePeriodRegister">
		<Address>0x138</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Boolean Name="AcquisitionFrameRateEnable" NameSpace="Standard">
		<pValue>AcquisitionFrameRateEnableRegister</pValue>
		<OnValue>1</OnValue>
		<OffValue>0</OffValue>
	</Boolean>
	<IntReg Name="AcquisitionFrameRateEnableRegister">
		<Address>0x1f0</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="TriggerSelector" NameSpace="Standard">
		<EnumEntry Name="FrameStart" NameSpace="Standard">
			<Value>0</Value>
		</EnumEntry>
		<EnumEntry Name="AcquisitionStart" NameSpace="Standard">
			<Value>1</Value>
		</EnumEntry>
		<pValue>TriggerSelectorInteger</pValue>
	</Enumeration>
	<Integer Name="TriggerSelectorInteger">
		<Value>0</Value>
	</Integer>
	<Enumeration Name="TriggerMode" NameSpace="Standard">
		<EnumEntry Name="Off" NameSpace="Standard">
			<Value>0</Value>
		</EnumEntry>
		<EnumEntry Name="On" NameSpace="Standard">
			<Value>1</Value>
		</EnumEntry>
		<pValue>TriggerModeRegister</pValue>
	</Enumeration>
	<IntReg Name="TriggerModeRegister">
		<Address>0x300</Address>
		<pIndex Offset="0x20">TriggerSelectorInteger</pIndex>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="TriggerSource" NameSpace="Standard">
		<EnumEntry Name="Line1" NameSpace="Standard">
			<Value>0</Value>
		</EnumEntry>
		<EnumEntry Name="Software" NameSpace="Standard">
			<Value>1</Value>
		</EnumEntry>
		<pValue>TriggerSourceRegister</pValue>
	</Enumeration>
	<IntReg Name="TriggerSourceRegister">
		<Address>0x304</Address>
		<pIndex Offset="0x20">TriggerSelectorInteger</pIndex>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Enumeration Name="TriggerActivation" NameSpace="Standard">
		<EnumEntry Name="RisingEdge" NameSpace="Standard">
			<Value>0</Value>
		</EnumEntry>
		<pValue>TriggerActivationRegister</pValue>
	</Enumeration>
	<IntReg Name="TriggerActivationRegister">
		<Address>0x308</Address>
		<pIndex Offset="0x20">TriggerSelectorInteger</pIndex>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Command Name="TriggerSoftware" NameSpace="Standard">
		<pValue>TriggerSoftwareCommandRegister</pValue>
		<CommandValue>1</CommandValue>
	</Command>
	<IntReg Name="TriggerSoftwareCommandRegister">
		<Address>0x30c</Address>
		<Length>4</Length>
		<AccessMode>WO</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Float Name="ExposureTimeAbs" NameSpace="Standard">
		<pValue>ExposureTimeRaw</pValue>
		<Min>10.0</Min>
		<Max>10000000.0</Max>
	</Float>
	<Integer Name="ExposureTimeRaw" NameSpace="Standard">
		<pValue>ExposureTimeRegister</pValue>
		<Min>10</Min>
		<Max>10000000</Max>
	</Integer>
	<IntReg Name="ExposureTimeRegister">
		<Address>0x120</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<Integer Name="GainRaw" NameSpace="Standard">
		<pValue>GainRegister</pValue>
		<Min>0</Min>
		<Max>500</Max>
	</Integer>
	<IntReg Name="GainRegister">
		<Address>0x110</Address>
		<Length>4</Length>
		<AccessMode>RW</AccessMode>
		<pPort>Device</pPort>
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
	<IntSwissKnife Name="PayloadSize" NameSpace="Standard">
		<pVariable Name="WIDTH">Width</pVariable>
		<pVariable Name="HEIGHT">Height</pVariable>
		<pVariable Name="PIXELFORMAT">PixelFormat</pVariable>
		<Formula>WIDTH * HEIGHT * ((PIXELFORMAT&gt;&gt;16)&amp;0xFF) / 8</Formula>
	</IntSwissKnife>
	<Integer Name="TLParamsLocked">
		<Value>0</Value>
		<Min>0</Min>
		<Max>1</Max>
	</Integer>
	<Port Name="Device" NameSpace="Standard">
	</Port>
</RegisterDescription>
